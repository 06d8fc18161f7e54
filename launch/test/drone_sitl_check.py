#!/usr/bin/python3
"""Judges a flight of launch/drone.launch on the free-running simulator in the driver's format.

Only this test reads the ground truth (ground_truth/state, sim/collision). It waits for the mission
to end (mission/state "done"), then checks on the true trajectory that the drone crossed the façade
and landed inside the house without collision (the mission completes; how near the landing zone's
centre it lands under the ardrone2 profile is the campaigns' measure, logged here); that the stack's
mission completed (its
result says "no_ground_truth" when the machine completed, as the stack has none); that the safety
gate let the flight through (take-off accepted, so the calibration check passed; no failsafe; a
watchdog hold over a video gap ends with the streams back); and that
ardrone/reset was never sent.

Private parameters: result_file, arena_file, timeout_s (wall seconds).
"""
import json
import math
import os
import time
import unittest

import rospy
import rostest
import yaml
from imav_msgs.msg import Collision, MissionState
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty, String


class DroneSitl(unittest.TestCase):
    def test_flight(self):
        result_file = rospy.get_param("~result_file")
        timeout_s = rospy.get_param("~timeout_s", 80.0)
        with open(rospy.get_param("~arena_file")) as f:
            arena = yaml.safe_load(f)
        facade_x = arena["house"]["min"][0]
        zone = arena["landing_zone"]
        truth, collisions, resets, safety, done, takeoffs = [], [], [], [], [], []
        rospy.Subscriber("ground_truth/state", Odometry, lambda m: truth.append(
            (m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z)))
        rospy.Subscriber("sim/collision", Collision, collisions.append)
        rospy.Subscriber("ardrone/reset", Empty, resets.append)
        rospy.Subscriber("ardrone/takeoff", Empty, takeoffs.append)
        rospy.Subscriber("safety/state", String, lambda m: safety.append(m.data))
        rospy.Subscriber("mission/state", MissionState, lambda m: done.append(m) if m.state == "done" else None)
        start = time.monotonic()
        while not done and time.monotonic() - start < timeout_s and not rospy.is_shutdown():
            time.sleep(0.1)
        wall = time.monotonic() - start
        self.assertTrue(done, "the mission did not end within %.0f wall seconds; safety: %s" % (timeout_s, safety))
        time.sleep(1.0)  # the drone settles; ground truth goes on
        rospy.loginfo("mission over after %.1f s wall; safety states: %s", wall, safety)
        self.assertTrue(os.path.exists(result_file), "no result file %s" % result_file)
        with open(result_file) as f:
            result = json.load(f)
        decisions = "\n".join("  %7.2f %-20s %s" % (d["t"], d["state"], d["text"]) for d in result["decisions"])
        context = "\nresult: %s\n%s" % ({k: v for k, v in result.items() if k != "decisions"}, decisions)
        # The stack has no ground truth: a completed mission reports exactly that.
        self.assertEqual(result["reason"], "no_ground_truth", context)
        self.assertEqual(result["pose_source"], "ekf", context)
        self.assertTrue(truth, "no ground truth received")
        self.assertTrue(takeoffs, "ardrone/takeoff never reached the driver" + context)
        self.assertEqual(len(resets), 0, "ardrone/reset was sent")
        # A video gap of the ardrone2 profile (frozen or undecodable frames, as the real link has)
        # may hold the drone for a moment; it must end with the streams back, never in a failsafe.
        self.assertFalse([s for s in safety if s.startswith(("failsafe", "manual"))],
                         "the safety gate intervened: %s" % safety)
        holds = [i for i, s in enumerate(safety) if s.startswith("hold")]
        for i in holds:
            self.assertTrue(i + 1 < len(safety) and "streams back" in safety[i + 1],
                            "a watchdog hold did not end with the streams back: %s" % safety)
        self.assertEqual(len(collisions), 0, "collisions: %s" % [c.with_ for c in collisions])
        crossed = any(x > facade_x + 0.5 for _, x, _, _ in truth)
        self.assertTrue(crossed, "the true trajectory never crossed the façade" + context)
        _, x, y, z = truth[-1]
        dist = math.hypot(x - zone["centre"][0], y - zone["centre"][1])
        rospy.loginfo("true final position (%.3f, %.3f, %.3f): %.3f m from the landing zone's centre", x, y, z, dist)
        house, wall = arena["house"], arena["house"].get("wall_thickness", 0.0)
        inside = (house["min"][0] + wall < x < house["max"][0] - wall and house["min"][1] + wall < y < house["max"][1] - wall)
        self.assertTrue(inside, "landed at (%.2f, %.2f), outside the house" % (x, y) + context)
        self.assertLess(z, 0.25, "not on the floor: z = %.2f" % z)


if __name__ == "__main__":
    rospy.init_node("drone_sitl_check")
    rostest.rosrun("imav_launch", "drone_sitl_check", DroneSitl)
