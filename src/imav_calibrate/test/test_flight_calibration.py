"""imav_calibrate on a rendered flight: the calibration manoeuvre flown under the ardrone2 profile
(H.264, late streams stamped on arrival, motion blur, auto-exposure, vignetting) through the lens
that profile draws for seed 1, which differs from the published camera_info, with the simulator's
rolling shutter off (see docs/calibration.md: with it on, fx stays about 4 px off). Only this test
reads the truth: the simulator's true lens (true_lens) and the bag's ground truth.

Asserts the issue's figures: fx, fy, cx, cy within 2 px and within 3 of their own sigmas; the
reprojection RMS within 1.2x the detector's corner error; PnP through the calibrated lens at most
1.1x its RMS through the true lens."""
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
BUILD = Path(os.environ.get("IMAV_BUILD") or ROOT / "build")
TOOLS = BUILD / "devel" / "lib"
SEED = 1


def workspace(cmd):
    """cmd in the workspace's environment (scripts/env.sh and the devel space)."""
    line = " ".join('"%s"' % c for c in cmd)
    return ["bash", "-c", 'source "%s/scripts/env.sh" && imav_source_devel && %s' % (ROOT, line)]


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    work = tmp_path_factory.mktemp("calibration_flight")
    bag, result = work / "flight.bag", work / "result.json"
    port = "11411"
    fly = ["env", "ROS_MASTER_URI=http://localhost:" + port, str(ROOT / "scripts" / "isolated.sh"), "roslaunch", "-p",
           port, str(ROOT / "launch" / "mission.launch"), "headless:=true", "sensor_profile:=ardrone2",
           "seed:=%d" % SEED, "mission_file:=%s" % (ROOT / "imav_mission" / "config" / "calibration.yaml"),
           "sim_params:={rolling_shutter_readout: 0.0}", "record:=true", "bag:=%s" % bag, "result:=%s" % result]
    done = subprocess.run(workspace(fly), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=400)
    assert bag.is_file(), "the flight recorded no bag:\n" + done.stdout.decode()[-3000:]
    truth = work / "true_lens.yaml"
    subprocess.run([str(TOOLS / "imav_sim" / "true_lens"), "--lens", "drawn", "--seed", str(SEED), "--out", str(truth)],
                   check=True)
    out = work / "calibration.json"
    run = subprocess.run(workspace([str(TOOLS / "imav_calibrate" / "imav_calibrate"), str(bag), "--out",
                                    str(work / "camera.yaml"), "--every", "2", "--image-delay", "0.05", "--evaluate",
                                    str(truth), "--json", str(out)]), stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    assert run.returncode == 0, run.stdout.decode()
    return json.loads(out.read_text()), run.stdout.decode()


def test_the_lens_is_recovered_within_2_px_and_3_sigma(flight):
    r, text = flight
    assert r["well_determined"], text
    for name in ("fx", "fy", "cx", "cy"):
        p, truth = r["parameters"][name], r["evaluation"]["true"][name]
        assert abs(p["value"] - truth) <= 2.0, "%s: %.3f against %.3f\n%s" % (name, p["value"], truth, text)
        assert abs(p["value"] - truth) <= 3.0 * p["sigma"], "%s: %.3f px off, sigma %.3f\n%s" % (
            name, p["value"] - truth, p["sigma"], text)


def test_reprojection_within_the_detectors_noise(flight):
    r, text = flight
    assert r["rms_after_px"] <= 1.2 * r["evaluation"]["corner_error_rms_px"], text
    assert r["rms_after_px"] < r["rms_before_px"], text


def test_pnp_through_the_calibrated_lens(flight):
    r, text = flight
    pnp = r["evaluation"]["pnp_rms_m"]
    assert r["evaluation"]["pnp_frames"] > 300, text
    assert pnp["calibrated"] <= 1.1 * pnp["true"], text
    assert pnp["nominal"] > pnp["calibrated"], text
