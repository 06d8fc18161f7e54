"""The NEES Monte Carlo: the chi2 band against tables, a filter whose covariance is right, one
over- and one underconfident, poses that cannot be judged, and imav_nees on bags."""
import json

import numpy as np
import pytest

import flight_bag as fb
from imav_analysis.nees import MonteCarlo, FlightNees, band, chi2_quantile, flight_nees
from imav_analysis.nees_cli import main
from imav_analysis.trajectory import Trajectory

COV = np.array([[0.010, 0.004, 0.0], [0.004, 0.020, 0.001], [0.0, 0.001, 0.005]])  # m^2


@pytest.mark.parametrize("p,k,table", [(0.975, 3, 9.348), (0.025, 3, 0.2158), (0.975, 30, 46.979),
                                       (0.025, 30, 16.791), (0.975, 100, 129.561), (0.025, 100, 74.222)])
def test_chi2_quantiles_match_the_tables(p, k, table):
    assert chi2_quantile(p, k) == pytest.approx(table, rel=1e-4)


def test_band_narrows_around_the_dof_with_more_flights():
    lo10, hi10 = band(10)
    lo100, hi100 = band(100)
    assert lo10 < lo100 < 3.0 < hi100 < hi10


def flights(error_scale, n_flights=30, poses=400, rate=20.0, seed=4):
    """Flights whose errors are drawn from error_scale^2 COV while the poses report COV."""
    rng = np.random.default_rng(seed)
    chol = np.linalg.cholesky(COV)
    out = []
    for f in range(n_flights):
        stamps = (np.arange(poses) * 1e9 / rate).astype(np.int64) + 1
        truth = Trajectory("gt", stamps, np.zeros((poses, 3)), np.tile([0, 0, 0, 1.0], (poses, 1)))
        errors = error_scale * rng.standard_normal((poses, 3)) @ chol.T
        ekf = Trajectory("ekf", stamps, errors, np.tile([0, 0, 0, 1.0], (poses, 1)), position_cov=np.tile(COV, (poses, 1, 1)))
        out.append(flight_nees(f"f{f}", ekf, truth))
    return out


def test_a_right_covariance_stays_inside_the_band():
    s = MonteCarlo(flights(1.0), bin_s=0.5).summary()
    assert s["bins"] == 40 and s["flights"] == 30
    assert s["inside"] >= 0.9 and s["above"] <= 0.05          # 0.95 expected, binomial sd 0.034
    assert s["mean_nees"] == pytest.approx(3.0, rel=0.05)     # 12000 samples: sd of the mean 0.02


def test_an_overconfident_filter_is_above_and_a_conservative_one_below():
    over = MonteCarlo(flights(1.5), bin_s=0.5).summary()      # true errors 1.5x what P says
    under = MonteCarlo(flights(0.6), bin_s=0.5).summary()
    assert over["above"] >= 0.95 and over["mean_nees"] == pytest.approx(3.0 * 1.5 ** 2, rel=0.05)
    assert under["below"] >= 0.95 and under["mean_nees"] == pytest.approx(3.0 * 0.6 ** 2, rel=0.05)


def test_one_sample_per_flight_and_bin_from_the_start_time():
    a = FlightNees("a", np.array([0.1, 0.2, 1.1, 1.2]), np.array([1.0, 100.0, 2.0, 100.0]), {})
    b = FlightNees("b", np.array([0.3, 1.4]), np.array([3.0, 4.0]), {})
    mc = MonteCarlo([a, b], bin_s=1.0, from_s=0.0)
    assert [(t, n, m) for t, n, m, _, _ in mc.bins] == [(0.0, 2, 2.0), (1.0, 2, 3.0)]
    assert [t for t, *_ in MonteCarlo([a, b], bin_s=1.0, from_s=1.0).bins] == [1.0]


def test_poses_without_truth_or_with_an_indefinite_covariance_are_counted_not_judged():
    stamps = np.array([1_000_000_000, 2_000_000_000, 3_000_000_000])
    truth = Trajectory("gt", stamps[:2], np.zeros((2, 3)), np.tile([0, 0, 0, 1.0], (2, 1)))
    bad = np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]])  # eigenvalues 3, -1, 1
    ekf = Trajectory("ekf", stamps, np.full((3, 3), 0.1), np.tile([0, 0, 0, 1.0], (3, 1)),
                     position_cov=np.stack([np.eye(3), bad, np.eye(3)]))
    f = flight_nees("x", ekf, truth)
    assert f.values.tolist() == pytest.approx([0.03])
    assert f.skipped == {"no ground truth within tolerance": 1, "covariance not positive definite": 1}


def write_flights(tmp_path, scale, n=6, seed=2):
    rng = np.random.default_rng(seed)
    chol = np.linalg.cholesky(COV)
    cov36 = np.zeros((6, 6))
    cov36[:3, :3], cov36[3:, 3:] = COV, 0.01 * np.eye(3)
    paths = []
    for i in range(n):
        path = tmp_path / f"flight{i}.bag"
        stamps = fb.frame_stamps(600)
        errors = scale * rng.standard_normal((len(stamps), 3)) @ chol.T
        with fb.open_bag(path) as bag:
            fb.write_ground_truth(bag, 600)
            fb.write_ekf(bag, stamps, lambda k, ns: ((np.array(fb.truth(ns)[0]) + errors[k]).tolist(),
                                                     fb.yaw_quaternion(fb.truth(ns)[1])),
                         covariance=lambda k, ns: cov36.reshape(-1).tolist())
        paths.append(str(path))
    return paths


def test_imav_nees_on_bags(tmp_path, capsys):
    out = tmp_path / "nees.json"
    assert main(write_flights(tmp_path, 1.0) + ["--from", "5", "--bin", "0.5", "--json", str(out)]) == 0
    summary = json.loads(out.read_text())["summary"]
    assert summary["flights"] == 6 and summary["bins"] == 12
    assert main(write_flights(tmp_path, 3.0) + ["--from", "5"]) == 1
    assert "check missed" in capsys.readouterr().err


def test_imav_nees_refuses_what_it_cannot_use(tmp_path, capsys):
    paths = write_flights(tmp_path, 1.0, n=2)
    assert main(paths[:1]) == 2
    assert "at least two flights" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(paths + ["--min-inside", "1.5"])
    assert "must lie in [0, 1]" in capsys.readouterr().err
    assert main(paths + ["--from", "100"]) == 2
    assert "no time bin" in capsys.readouterr().err
