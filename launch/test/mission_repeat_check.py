#!/usr/bin/python3
"""Flies the full mission twice with the same seed, live and at the same time, each on a ROS master
of its own (one master has one /clock), and asserts that the flights are identical: the results
JSON equal in every field but the wall-clock ones (wall_time_s, real_time_factor), so the final
ground-truth position bit for bit, the same sim_time_s and the same decisions at the same times,
and the same digest of every command the mission sent (logged when the mission ends). Each run
records a bag; when the flights differ, the failure names the first differing decision, the
warnings only one run logged and the first message that differs between the bags.

Private parameters: seed (1), launch_file (mission.launch), timeout_s (wall seconds per run, 240),
args (extra roslaunch arguments, a string), reset_from_seed (none): when set, the second run is a
warm one: it flies that seed first, then /simulator/seed is set to `seed` and the whole stack is
reset through /monitor/reset_stack (every module's ~reset), and its second flight must equal the
first run's fresh launch bit for bit.
"""
import collections
import io
import itertools
import json
import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest

WALL_CLOCK_KEYS = ("wall_time_s", "real_time_factor")
# Compared message by message in the two runs' bags when the flights differ, in the pipeline's
# order: the simulator's sensors and truth (the frame corners in view), the detector, PnP, the EKF,
# the mission (names.h constants).
COMPARED = ("kImu", "kNavdata", "kGroundTruth", "kGroundTruthCorners", "kLandmarks", "kPnpFrame", "kEkfOdom",
            "kEkfStatus", "kMissionState")
# Warnings that a run was not in lockstep: the simulator gave up waiting for an answer or started
# without its listeners, or the mission answered every tick at once.
LOCKSTEP_BROKEN = ("lockstep: no sim/ack", "starting anyway", "NOT lockstep")
DIGEST = re.compile(r"command digest ([0-9a-f]{16}) over (\d+) answers")
# A warning or error anywhere in a line (stderr lands inside stdout's buffered lines): level, sim
# time, text up to the colour reset.
WARNING = re.compile(r"\[ (WARN|ERROR|FATAL)\] \[[0-9.]+(?:, ([0-9.]+))?\]: ([^\x1b\n]*)")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Run:
    """One roslaunch of the mission on a master of its own; `warm`: it stays up after the mission."""

    def __init__(self, name, workdir, launch_file, seed, extra_args, warm=False):
        self.name = name
        self.result = os.path.join(workdir, name + ".json")
        self.log = os.path.join(workdir, name + ".log")
        port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port, ROS_LOG_DIR=os.path.join(workdir, name))
        self.bag = os.path.join(workdir, name + ".bag")
        # The bag (recorded over TCP, never in the loop) tells, when the flights differ, which
        # message parted first. A warm run flies twice, so it records none.
        record = ["exit_when_done:=false"] if warm else ["record:=true", "bag:=" + self.bag]
        cmd = ["roslaunch", "-p", str(port), launch_file, "headless:=true", "seed:=%d" % seed,
               "result:=" + self.result] + record + extra_args
        with open(self.log, "w") as log:
            self.process = subprocess.Popen(cmd, env=self.env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)

    def wait_for_result(self, deadline):
        """True when the result file is there before the deadline (and the launch still runs)."""
        while not os.path.exists(self.result) and self.process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)
        return os.path.exists(self.result)

    def reset_to(self, seed):
        """The next flight with `seed`: the parameter set, then every module reset, as a warm
        campaign worker does it."""
        os.remove(self.result)
        for cmd in (["rosparam", "set", "/simulator/seed", str(seed)], ["rosservice", "call", "/monitor/reset_stack"]):
            done = subprocess.run(cmd, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                  timeout=60)
            if done.returncode != 0 or "success: False" in done.stdout:
                raise AssertionError("%s: %s" % (" ".join(cmd), done.stdout))

    def wait(self, deadline):
        """True when the launch ended by itself before the deadline; else it is stopped."""
        while self.process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)
        ended = self.process.poll() is not None
        self.stop()
        return ended

    def stop(self):
        """Takes the launch's whole process group down if it still runs."""
        if self.process.poll() is not None:
            return
        os.killpg(self.process.pid, signal.SIGINT)
        try:
            self.process.wait(15)
        except subprocess.TimeoutExpired:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()

    def log_text(self):
        with open(self.log, errors="replace") as f:
            return f.read()

    def warnings(self):
        """(sim time, level, text) of every warning and error in the log."""
        return [(m.group(2) or "", m.group(1), m.group(3)) for m in WARNING.finditer(self.log_text())]


def _blank_run_dependent(msg):
    """Zeroes what differs in any two runs: wall-clock durations, and the header's sequence number
    (counted per connection, so from whenever the recorder subscribed)."""
    msg.header.seq = 0
    if hasattr(msg, "processing_time_ms"):
        msg.processing_time_ms = 0.0
    for estimate in getattr(msg, "estimates", []):
        estimate.time_us = 0.0


def first_bag_difference(runs):
    """The earliest stamp at which a compared topic holds different messages in the two bags
    (a recorder's links may come up at different moments, so messages are matched by stamp)."""
    import rosbag
    from imav_analysis.names import default_names_header, parse_names

    def load(path, compared):
        by_topic = collections.defaultdict(lambda: collections.defaultdict(list))
        with rosbag.Bag(path) as bag:
            for topic, msg, _ in bag.read_messages(topics=compared):
                _blank_run_dependent(msg)
                buf = io.BytesIO()
                msg.serialize(buf)
                by_topic[topic][msg.header.stamp.to_nsec()].append(buf.getvalue())
        return by_topic

    try:
        with open(default_names_header(), encoding="utf-8") as f:
            topics = parse_names(f.read())["topics"]
        compared = ["/" + topics[c] for c in COMPARED]
        a, b = (load(run.bag, compared) for run in runs)
    except Exception as e:  # a diagnosis only: any unreadable bag is reported, never fatal
        return "the bags could not be compared (%s: %s)" % (type(e).__name__, e)
    first = None
    for topic in compared:
        for stamp in sorted(set(a[topic]) & set(b[topic])):
            if a[topic][stamp] != b[topic][stamp]:
                if first is None or stamp < first[0]:
                    first = (stamp, topic)
                break
    if first is None:
        return "the bags agree wherever both hold a message on %s" % ", ".join(compared)
    return "the first message that differs between the bags: %s at t=%.3f s" % (first[1], first[0] * 1e-9)


def divergence(first, second, runs):
    """Where two flights part: the first differing decision, the warnings only one run logged,
    the result fields that differ and the first differing message in their bags, so that a failure
    in CI says what happened without its logs."""
    lines = []
    for i, (a, b) in enumerate(itertools.zip_longest(first["decisions"], second["decisions"])):
        if a != b:
            lines.append("first differing decision, #%d:\n  first:  %s\n  second: %s" % (i, a, b))
            break
    for run, other in (runs, runs[::-1]):
        theirs = collections.Counter(other.warnings())
        only = []
        for w in run.warnings():
            if theirs[w] > 0:
                theirs[w] -= 1
            else:
                only.append(w)
        if only:
            lines.append("warnings only the %s run logged (sim t, level, text):" % run.name)
            lines += ["  %s %s %s" % w for w in only[:15]]
    for key in sorted(set(first) | set(second)):
        if key != "decisions" and first.get(key) != second.get(key):
            lines.append("%s: %s != %s" % (key, first.get(key), second.get(key)))
    lines.append(first_bag_difference(runs))
    return "the two flights differ:\n" + "\n".join(lines)


class MissionRepeat(unittest.TestCase):
    def test_same_seed_same_flight(self):
        seed = rospy.get_param("~seed", 1)
        launch_file = rospy.get_param("~launch_file")
        timeout_s = rospy.get_param("~timeout_s", 240.0)
        extra_args = shlex.split(rospy.get_param("~args", ""))
        reset_from = rospy.get_param("~reset_from_seed", None)
        workdir = tempfile.mkdtemp(prefix="imav_mission_repeat_")
        runs = [Run("first", workdir, launch_file, seed, extra_args)]
        if reset_from is None:
            runs.append(Run("second", workdir, launch_file, seed, extra_args))
        else:
            runs.append(Run("warm", workdir, launch_file, int(reset_from), extra_args, warm=True))
        for run in runs:
            self.addCleanup(run.stop)  # no launch outlives a failed assertion
        deadline = time.monotonic() + timeout_s
        if reset_from is not None:
            warm = runs[1]
            self.assertTrue(warm.wait_for_result(deadline), "the warm run's first flight (seed %s) wrote no result; "
                            "log %s" % (reset_from, warm.log))
            warm.reset_to(seed)
            self.assertTrue(warm.wait_for_result(deadline), "the warm run's flight after the reset wrote no result; "
                            "log %s" % warm.log)
        results, digests = [], []
        for run in runs:
            ended = run.wait(deadline) if run.name != "warm" else (run.stop() or True)
            tail = "\n".join(run.log_text().splitlines()[-30:])
            self.assertTrue(ended, "%s run did not end within %.0f wall s; log %s:\n%s" % (run.name, timeout_s, run.log, tail))
            self.assertTrue(os.path.exists(run.result), "%s run wrote no result; log %s:\n%s" % (run.name, run.log, tail))
            for warning in LOCKSTEP_BROKEN:
                self.assertNotIn(warning, run.log_text(), "%s run broke lockstep (see %s)" % (run.name, run.log))
            with open(run.result) as f:
                results.append(json.load(f))
            # The warm run is stopped as soon as its second flight's result is written, and the log
            # line with that flight's digest may not have reached the log yet: its result's own.
            digests.append([(results[-1]["command_digest"], str(results[-1]["answers"]))] if run.name == "warm"
                           else DIGEST.findall(run.log_text()))
        first, second = ({k: v for k, v in r.items() if k not in WALL_CLOCK_KEYS} for r in results)
        rospy.loginfo("flights of seed %d: %s", seed, json.dumps({k: v for k, v in first.items() if k != "decisions"}))
        if first != second:
            self.fail(divergence(first, second, runs) + "\nlogs in " + workdir)
        for run, digest in zip(runs, digests):
            self.assertEqual(len(digest), 1, "%s run: no single command digest in %s" % (run.name, run.log))
        self.assertEqual(digests[0], digests[1], "command digest, answers")
        # A whole flight, so that every stage of the mission is compared.
        self.assertTrue(first["success"], "the flight itself failed: %s" % first["reason"])
        shutil.rmtree(workdir)  # kept when the test fails, for the logs


if __name__ == "__main__":
    rospy.init_node("mission_repeat_check")
    rostest.rosrun("imav_launch", "mission_repeat_check", MissionRepeat)
