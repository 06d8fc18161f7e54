"""The analysis of a bag with known errors gives exactly the constructed numbers."""
import csv
import json
import math
import os

import pytest

import flight_bag as fb
import known_errors as ke
from imav_analysis import cli

TOL = 1e-9


def run(bag, out, *extra):
    return cli.main([str(bag), "--out", str(out), "--no-figures", *extra])


@pytest.fixture(scope="module")
def analysed(tmp_path_factory):
    d = tmp_path_factory.mktemp("exact")
    bag = ke.write(d / "known.bag")
    assert run(bag, d / "out") == 0
    with open(d / "out" / "results.json", encoding="utf-8") as f:
        return d, json.load(f)


def test_offset_method_statistics(analysed):
    _, doc = analysed
    s = doc["sources"]["offset"]
    p = s["position"]
    assert s["estimates"] == ke.N_FRAMES and s["matched"] == ke.N_FRAMES and s["unmatched"] == 0
    assert p["rms"] == pytest.approx(math.sqrt(sum(e * e for e in ke.OFFSET)), abs=TOL)
    for axis, e in zip("xyz", ke.OFFSET):
        assert p["rms_axis"][axis] == pytest.approx(abs(e), abs=TOL)
        assert p["mean_axis"][axis] == pytest.approx(e, abs=TOL)
    assert p["mean"] == pytest.approx(p["rms"], abs=TOL)
    assert p["median"] == pytest.approx(p["rms"], abs=TOL)
    assert p["std"] == pytest.approx(0.0, abs=TOL)
    assert (p["max_abs"], p["max_abs_axis"]) == (pytest.approx(0.2, abs=TOL), "y")
    assert (p["min_abs"], p["min_abs_axis"]) == (pytest.approx(0.05, abs=TOL), "z")
    assert s["orientation"]["rms_deg"] == pytest.approx(ke.OFFSET_YAW_DEG, abs=1e-7)
    assert s["orientation"]["max_deg"] == pytest.approx(ke.OFFSET_YAW_DEG, abs=1e-7)
    assert s["latency"]["median_s"] == pytest.approx(ke.PNP_LATENCY_NS * 1e-9, abs=TOL)
    assert s["success_rate"] == pytest.approx(1.0)


def test_alternating_method_statistics(analysed):
    _, doc = analysed
    s = doc["sources"]["alternating"]
    p = s["position"]
    failures = sum(1 for k in range(ke.N_FRAMES) if k % 5 == 4)
    assert s["estimates"] == ke.N_FRAMES - failures
    assert s["failures"] == {"too few points": failures}
    assert s["success_rate"] == pytest.approx((ke.N_FRAMES - failures) / ke.N_FRAMES, abs=TOL)
    norm = math.sqrt(sum(e * e for e in ke.ALTERNATING))
    assert p["rms"] == pytest.approx(norm, abs=TOL)
    assert p["mean"] == pytest.approx(norm, abs=TOL)
    kept = [k for k in range(ke.N_FRAMES) if k % 5 != 4]
    mean_sign = sum(1 if k % 2 == 0 else -1 for k in kept) / len(kept)
    for axis, e in zip("xyz", ke.ALTERNATING):
        assert p["rms_axis"][axis] == pytest.approx(abs(e), abs=TOL)
        assert p["mean_axis"][axis] == pytest.approx(e * mean_sign, abs=TOL)
    assert (p["max_abs"], p["max_abs_axis"]) == (pytest.approx(0.4, abs=TOL), "z")
    assert (p["min_abs"], p["min_abs_axis"]) == (pytest.approx(0.02, abs=TOL), "y")
    assert s["orientation"]["max_deg"] == pytest.approx(0.0, abs=1e-6)


def test_ramp_method_statistics(analysed):
    _, doc = analysed
    p = doc["sources"]["ramp"]["position"]
    norms = sorted(math.sqrt(sum(e * e for e in ke.ramp_error(k))) for k in range(ke.N_FRAMES))
    mean = sum(norms) / len(norms)
    assert p["rms"] == pytest.approx(math.sqrt(sum(v * v for v in norms) / len(norms)), abs=TOL)
    assert p["mean"] == pytest.approx(mean, abs=TOL)
    assert p["std"] == pytest.approx(math.sqrt(sum((v - mean) ** 2 for v in norms) / len(norms)), abs=TOL)
    assert p["median"] == pytest.approx((norms[49] + norms[50]) / 2, abs=TOL)
    assert p["max_3d"] == pytest.approx(norms[-1], abs=TOL)
    assert p["rms_axis"]["x"] == pytest.approx(
        0.01 * math.sqrt(sum((k + 1) ** 2 for k in range(ke.N_FRAMES)) / ke.N_FRAMES), abs=TOL)
    assert (p["max_abs"], p["max_abs_axis"]) == (pytest.approx(0.01 * ke.N_FRAMES, abs=TOL), "x")
    assert p["max_abs_time"] == pytest.approx(ke.FRAMES[-1] * 1e-9, abs=TOL)
    assert (p["min_abs"], p["min_abs_axis"]) == (pytest.approx(0.002, abs=TOL), "z")


def test_ekf_interpolated_truth_and_ratio(analysed):
    _, doc = analysed
    s = doc["sources"]["ekf"]
    assert s["estimates"] == len(ke.EKF_STAMPS) and s["unmatched"] == 1
    # Every matched EKF stamp sits 5 ms after a ground-truth sample: interpolated, exact on a line.
    assert s["position"]["rms"] == pytest.approx(math.sqrt(sum(e * e for e in ke.EKF_OFFSET)), abs=TOL)
    for axis, e in zip("xyz", ke.EKF_OFFSET):
        assert s["position"]["mean_axis"][axis] == pytest.approx(e, abs=TOL)
    assert s["orientation"]["max_deg"] == pytest.approx(0.0, abs=1e-6)
    assert doc["best_single_frame_method"] == "offset"
    # The ratio takes the EKF over the best method's span only (the first sample is before it).
    span = doc["ekf_over_best_span"]
    assert span["n"] == sum(1 for ns in ke.EKF_STAMPS if ke.FRAMES[0] <= ns <= ke.FRAMES[-1])
    assert span["rms"] == pytest.approx(math.sqrt(sum(e * e for e in ke.EKF_OFFSET)), abs=TOL)
    assert doc["ekf_to_best_rms_ratio"] == pytest.approx(
        math.sqrt(sum(e * e for e in ke.EKF_OFFSET)) / math.sqrt(sum(e * e for e in ke.OFFSET)), abs=TOL)


def test_detector_rate_and_corner_error(analysed):
    _, doc = analysed
    d = doc["detector"]
    seen = sum(1 for k in range(ke.N_FRAMES) if ke.detected(k))
    assert (d["images"], d["frames_with_landmark"]) == (ke.N_FRAMES, seen)
    assert d["images_counted_on"] == fb.NAMES.front_image
    assert d["rate"] == pytest.approx(seen / ke.N_FRAMES, abs=TOL)
    c = doc["corners"]
    three = sum(1 for k in range(ke.N_FRAMES) if ke.detected(k) and k % 4 == 1)
    assert c["n"] == 4 * (seen - three) + 3 * three
    shift = math.hypot(*ke.CORNER_SHIFT)
    assert c["rms_px"] == pytest.approx(shift, abs=TOL)
    assert c["max_px"] == pytest.approx(shift, abs=TOL)
    assert c["rms_per_coordinate_px"] == pytest.approx(shift / math.sqrt(2), abs=TOL)
    assert c["bias_px"] == pytest.approx(list(ke.CORNER_SHIFT), abs=TOL)
    assert (c["false_landmarks"], c["missed_landmarks"]) == (0, ke.N_FRAMES - seen)


def test_bound_uses_the_best_methods_detected_frames_and_scales_with_sigma(analysed, tmp_path):
    d, doc = analysed
    b = doc["cramer_rao_bound"]
    seen = sum(1 for k in range(ke.N_FRAMES) if ke.detected(k))
    assert b["method"] == "offset" and b["frames"] == seen and b["frames_skipped"] == ke.N_FRAMES - seen
    # Every estimate says it used 4 corners: the frames where the detector marked one invalid and
    # those with no detection differ from the corners the bound takes.
    three = sum(1 for k in range(ke.N_FRAMES) if ke.detected(k) and k % 4 == 1)
    assert b["frames_point_count_mismatch"] == three + (ke.N_FRAMES - seen)
    assert b["sigma_px"] == pytest.approx(math.hypot(*ke.CORNER_SHIFT) / math.sqrt(2), abs=TOL)
    assert b["ratio"] == pytest.approx(b["method_rms_m"] / b["bound_rms_m"], abs=TOL)
    assert b["method_rms_m"] == pytest.approx(math.sqrt(sum(e * e for e in ke.OFFSET)), abs=TOL)
    # The bound is linear in the pixel noise.
    for sigma in (1.0, 2.0):
        assert run(d / "known.bag", tmp_path / f"s{sigma}", "--sigma-px", str(sigma)) == 0
        with open(tmp_path / f"s{sigma}" / "results.json", encoding="utf-8") as f:
            bs = json.load(f)["cramer_rao_bound"]
        assert bs["sigma_source"] == "--sigma-px"
        assert bs["bound_rms_m"] == pytest.approx(b["bound_rms_m"] * sigma / b["sigma_px"], rel=1e-9)


def test_distance_bins(analysed):
    _, doc = analysed
    bins = [b for b in doc["distance_bins"] if b["source"] == "offset"]
    facade_x = doc["info"]["facade_x_m"]
    expected = {}
    for ns in ke.FRAMES:
        b = math.floor(facade_x - fb.truth(ns)[0][0])
        expected[b] = expected.get(b, 0) + 1
    assert {int(b["from_m"]): b["n"] for b in bins} == expected
    for b in bins:
        assert b["to_m"] - b["from_m"] == pytest.approx(1.0)
        assert b["rms"] == pytest.approx(math.sqrt(sum(e * e for e in ke.OFFSET)), abs=TOL)


def test_tum_export(analysed):
    d, _ = analysed
    with open(d / "out" / "tum" / "offset.tum", encoding="utf-8") as f:
        lines = [line for line in f.read().splitlines() if not line.startswith("#")]
    assert len(lines) == ke.N_FRAMES
    for k in (0, ke.N_FRAMES - 1):
        (p, q) = ke.offset(k, ke.FRAMES[k])
        fields = lines[k].split()
        assert fields[0] == f"{ke.FRAMES[k] // 10**9}.{ke.FRAMES[k] % 10**9:09d}"
        assert [float(v) for v in fields[1:]] == pytest.approx([*p, *q], abs=1e-9)
    with open(d / "out" / "tum" / "ground_truth.tum", encoding="utf-8") as f:
        assert sum(1 for line in f if not line.startswith("#")) == ke.N_GT
    names = sorted(os.listdir(d / "out" / "tum"))
    assert names == ["alternating.tum", "ekf.tum", "ground_truth.tum", "offset.tum", "ramp.tum"]


def test_csv_and_markdown_tables(analysed):
    d, doc = analysed
    with open(d / "out" / "table.csv", newline="", encoding="utf-8") as f:
        rows = {r["source"]: r for r in csv.DictReader(f)}
    assert sorted(rows) == ["alternating", "ekf", "offset", "ramp"]
    for name, r in rows.items():
        p = doc["sources"][name]["position"]
        assert float(r["rms_m"]) == p["rms"]
        assert float(r["max_abs_m"]) == p["max_abs"] and r["max_abs_axis"] == p["max_abs_axis"]
        assert float(r["min_abs_m"]) == p["min_abs"] and r["min_abs_axis"] == p["min_abs_axis"]
        assert int(r["matched"]) == doc["sources"][name]["matched"]
    assert float(rows["offset"]["rms_y_m"]) == pytest.approx(0.2, abs=TOL)
    with open(d / "out" / "table.md", encoding="utf-8") as f:
        md = f.read()
    assert "| offset | 100 | 100.0 % | 0.2291 | 0.1000 | 0.2000 | 0.0500 |" in md
    assert "0.2000 (y) | 0.0500 (z)" in md
    assert "| RPnP | 0.3711 | absent |" in md


def test_pose_topics_give_the_same_metrics(tmp_path, analysed):
    _, doc = analysed
    bag = ke.write(tmp_path / "poses.bag", pose_topics=True)
    assert run(bag, tmp_path / "out") == 0
    with open(tmp_path / "out" / "results.json", encoding="utf-8") as f:
        other = json.load(f)
    assert other["info"]["pnp_source"] == ", ".join(f"/pnp/{m}/pose" for m in sorted(ke.METHODS))
    for m in ke.METHODS:
        mine, theirs = other["sources"][m]["position"], doc["sources"][m]["position"]
        for key in ("n", "rms", "mean", "std", "median", "max_abs", "min_abs"):
            assert mine[key] == pytest.approx(theirs[key], abs=TOL)
        assert (mine["max_abs_axis"], mine["min_abs_axis"]) == (theirs["max_abs_axis"], theirs["min_abs_axis"])


def test_figures_are_written(analysed, tmp_path):
    d, _ = analysed
    assert cli.main([str(d / "known.bag"), "--out", str(tmp_path)]) == 0
    for name in ("fig3_estimates.png", "fig5_abs_error.png", "error_vs_distance.png", "crb_bound.png"):
        with open(tmp_path / name, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
