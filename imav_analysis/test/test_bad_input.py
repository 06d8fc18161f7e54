"""Bags the analysis cannot use: refused with exit code 2 and a message, never a traceback."""
import contextlib
import io
import json
import math
import os
import subprocess
import sys

import pytest

import flight_bag as fb
import known_errors as ke
from imav_analysis import cli

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "imav_analyze")


def analyze(*args):
    """In process (fast); an exception escaping main fails the test, as a traceback would."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            rc = cli.main([str(a) for a in args])
        except SystemExit as e:  # argparse's usage errors
            rc = e.code
    return rc, err.getvalue()


def analyze_script(*args):
    p = subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True, text=True, timeout=120)
    assert "Traceback" not in p.stderr, p.stderr
    return p.returncode, p.stderr


def test_bag_without_ground_truth_or_estimates_names_them(tmp_path):
    with fb.open_bag(tmp_path / "camera.bag") as bag:
        for ns in ke.FRAMES[:5]:
            fb.write_image(bag, ns)
    rc, err = analyze_script(tmp_path / "camera.bag", "--out", tmp_path / "out")
    assert rc == 2
    assert "/ground_truth/state (nav_msgs/Odometry)" in err
    assert "/pnp/frame (imav_msgs/PnpFrame)" in err and "/ekf/odom (nav_msgs/Odometry)" in err
    assert "/ardrone/front/image_raw (sensor_msgs/Image, 5)" in err  # what the bag does hold
    assert not (tmp_path / "out").exists()


def test_bag_with_ground_truth_only_names_the_estimate_topics(tmp_path):
    with fb.open_bag(tmp_path / "gt.bag") as bag:
        fb.write_ground_truth(bag, 30)
    rc, err = analyze(tmp_path / "gt.bag")
    assert rc == 2
    assert "/ground_truth/state (" not in err.split("needs:")[1].split("The bag holds")[0]
    assert "one of /pnp/frame" in err and "/pnp/<method>/pose" in err


def test_required_topic_missing(tmp_path):
    bag = ke.write(tmp_path / "known.bag")
    rc, err = analyze(bag, "--require", "mission/state", "--no-figures", "--out", tmp_path / "out")
    assert rc == 2 and "/mission/state (required by --require)" in err


def test_topic_of_the_wrong_type(tmp_path):
    with fb.open_bag(tmp_path / "wrong.bag") as bag:
        fb.write_ground_truth(bag, 30)
        fb.write_image(bag, ke.FRAMES[0])
        bag.write(fb.NAMES.ekf_odom, bag_image(), fb.stamp(ke.FRAMES[0]))
    rc, err = analyze(tmp_path / "wrong.bag")
    assert rc == 2 and "/ekf/odom is sensor_msgs/Image, expected nav_msgs/Odometry" in err


def bag_image():
    from sensor_msgs.msg import Image
    return Image()


def test_empty_bag(tmp_path):
    with fb.open_bag(tmp_path / "empty.bag"):
        pass
    rc, err = analyze_script(tmp_path / "empty.bag")
    assert rc == 2 and "holds no messages" in err


@pytest.mark.parametrize("content", [b"", b"not a bag at all\n" * 10])
def test_file_that_is_not_a_bag(tmp_path, content):
    (tmp_path / "junk.bag").write_bytes(content)
    rc, err = analyze(tmp_path / "junk.bag")
    assert rc == 2 and "not a readable ROS bag" in err


def test_truncated_bag(tmp_path):
    bag = ke.write(tmp_path / "known.bag")
    data = bag.read_bytes()
    (tmp_path / "cut.bag").write_bytes(data[: len(data) // 2])
    rc, err = analyze_script(tmp_path / "cut.bag")
    assert rc == 2 and "cut.bag" in err


def test_missing_file_and_bad_options(tmp_path):
    rc, err = analyze(tmp_path / "nothing.bag")
    assert rc == 2 and "no such bag file" in err
    bag = ke.write(tmp_path / "known.bag")
    rc, err = analyze(bag, "--max-rms", "offset")
    assert rc == 2 and "SOURCE=METRES" in err
    rc, err = analyze(bag, "--tolerance", "-1")
    assert rc == 2 and "positive" in err
    rc, err = analyze(bag, "--best", "nosuch", "--no-figures", "--out", tmp_path / "o")
    assert rc == 2 and "--best nosuch" in err
    rc, err = analyze(bag, "--arena", tmp_path / "none.yaml")
    assert rc == 2 and "arena: cannot read file" in err  # imav::LoadArena's own words


def test_checks_decide_the_exit_code(tmp_path):
    bag = ke.write(tmp_path / "known.bag")
    common = ["--no-figures", "--out", tmp_path / "out"]
    assert analyze(bag, *common, "--max-rms", "offset=0.3", "--max-ekf-ratio", "0.5",
                   "--expect-methods", "offset,ramp,alternating", "--min-detection-rate", "0.7")[0] == 0
    rc, err = analyze(bag, *common, "--max-rms", "offset=0.2", "--max-rms", "ekf=1")
    assert rc == 1 and "check missed: max-rms offset" in err and "max-rms ekf" not in err
    rc, err = analyze(bag, *common, "--expect-methods", "offset,iterative")
    assert rc == 1 and "expect-method iterative" in err and "expect-method offset" not in err
    rc, err = analyze(bag, *common, "--max-ekf-ratio", "0.1", "--max-corner-rms", "0.4")
    assert rc == 1 and "max-ekf-ratio" in err and "max-corner-rms" in err
    rc, err = analyze(bag, *common, "--max-crb-ratio", "1000")
    assert rc == 0


def test_ok_estimates_with_a_non_finite_pose_are_left_out_and_reported(tmp_path):
    def broken(k, ns):
        p, yaw = fb.truth(ns)
        return ((math.nan, p[1], p[2]) if k == 3 else p), fb.yaw_quaternion(yaw)

    with fb.open_bag(tmp_path / "nan.bag") as bag:
        fb.write_ground_truth(bag, 30)
        fb.write_pnp_frames(bag, fb.frame_stamps(30), {"broken": broken})
    rc, _ = analyze(tmp_path / "nan.bag", "--no-figures", "--out", tmp_path / "out")
    assert rc == 0
    with open(tmp_path / "out" / "results.json", encoding="utf-8") as f:
        doc = json.load(f)
    assert doc["sources"]["broken"]["estimates"] == 9 and doc["sources"]["broken"]["non_finite"] == 1
    assert doc["sources"]["broken"]["position"]["rms"] == pytest.approx(0.0, abs=1e-12)
    assert any("non-finite" in w for w in doc["info"]["warnings"])


def test_a_method_that_always_fails_and_a_bag_with_the_ekf_only(tmp_path):
    with fb.open_bag(tmp_path / "fails.bag") as bag:
        fb.write_ground_truth(bag, 30)
        fb.write_pnp_frames(bag, fb.frame_stamps(30), {"never": lambda k, ns: None, "offset": ke.offset})
    rc, err = analyze(tmp_path / "fails.bag", "--out", tmp_path / "a", "--expect-methods", "never,offset")
    assert rc == 1 and "expect-method never" in err and "expect-method offset" not in err
    with open(tmp_path / "a" / "results.json", encoding="utf-8") as f:
        doc = json.load(f)
    assert doc["sources"]["never"]["position"] == {"n": 0}
    assert doc["sources"]["never"]["failures"] == {"too few points": 10}
    assert doc["best_single_frame_method"] == "offset"
    assert doc["cramer_rao_bound"]["sigma_px"] is None  # no corners in the bag, no --sigma-px

    with fb.open_bag(tmp_path / "ekf.bag") as bag:
        fb.write_ground_truth(bag, 30)
        fb.write_ekf(bag, fb.gt_stamps(30), ke.ekf)
    rc, err = analyze(tmp_path / "ekf.bag", "--out", tmp_path / "b", "--max-ekf-ratio", "0.5", "--max-crb-ratio", "2")
    assert rc == 1 and "max-ekf-ratio" in err and "max-crb-ratio" in err
    with open(tmp_path / "b" / "table.csv", encoding="utf-8") as f:
        assert [line.split(",")[0] for line in f.read().splitlines()] == ["source", "ekf"]


def test_images_are_counted_on_camera_info_or_sim_ticks_without_the_image_topic(tmp_path):
    from imav_msgs.msg import SimTick
    from sensor_msgs.msg import CameraInfo

    stamps = fb.frame_stamps(30)
    for kind in ("camera_info", "sim_tick"):
        with fb.open_bag(tmp_path / f"{kind}.bag") as bag:
            fb.write_ground_truth(bag, 30)
            fb.write_pnp_frames(bag, stamps[:4], {"offset": ke.offset})
            fb.write_detections(bag, fb.NAMES.landmarks, stamps[0], [fb.landmark("door", ke.TRUE_CORNERS)])
            for ns in stamps:
                if kind == "camera_info":
                    msg, topic = CameraInfo(), fb.NAMES.front_camera_info
                else:
                    msg, topic = SimTick(image_published=ns != stamps[-1]), fb.NAMES.sim_tick
                msg.header.stamp = fb.stamp(ns)
                bag.write(topic, msg, fb.stamp(ns))
        assert analyze(tmp_path / f"{kind}.bag", "--no-figures", "--out", tmp_path / kind)[0] == 0
        with open(tmp_path / kind / "results.json", encoding="utf-8") as f:
            d = json.load(f)["detector"]
        images = len(stamps) - (kind == "sim_tick")
        assert (d["images"], d["frames_with_landmark"], d["rate"]) == (images, 1, pytest.approx(1 / images))
        assert d["images_counted_on"] == (fb.NAMES.front_camera_info if kind == "camera_info" else fb.NAMES.sim_tick)
