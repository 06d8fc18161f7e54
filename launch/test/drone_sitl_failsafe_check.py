#!/usr/bin/python3
"""Judges a failsafe of drone.launch's safety gate on the SITL simulator, on the ground truth.

Waits for safety/state to report a failsafe starting with ~expect_failsafe, then for the true
drone to be on the floor (z below 0.25 m, still) within ~land_within_s wall seconds of it;
checks there was no collision and that ardrone/reset was never sent. Private parameters:
expect_failsafe, timeout_s (for the failsafe), land_within_s, min_height (m the true drone must
have reached: it flew; 0 skips).
"""
import time
import unittest

import rospy
import rostest
from imav_msgs.msg import Collision
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty, String


class DroneFailsafe(unittest.TestCase):
    def test_failsafe(self):
        expect = rospy.get_param("~expect_failsafe")
        timeout_s = rospy.get_param("~timeout_s", 40.0)
        land_within_s = rospy.get_param("~land_within_s", 10.0)
        truth, collisions, resets, safety = [], [], [], []
        rospy.Subscriber("ground_truth/state", Odometry, lambda m: truth.append(
            (time.monotonic(), m.pose.pose.position.z, m.twist.twist.linear.z)))
        rospy.Subscriber("sim/collision", Collision, collisions.append)
        rospy.Subscriber("ardrone/reset", Empty, resets.append)
        rospy.Subscriber("safety/state", String, lambda m: safety.append((time.monotonic(), m.data)))
        start = time.monotonic()
        tripped = None
        while tripped is None and time.monotonic() - start < timeout_s and not rospy.is_shutdown():
            tripped = next((t for t, s in safety if s.startswith("failsafe: " + expect)), None)
            time.sleep(0.05)
        self.assertIsNotNone(tripped, "no failsafe '%s' within %.0f s: %s" % (expect, timeout_s, safety))
        min_height = rospy.get_param("~min_height", 0.3)
        if min_height > 0:
            self.assertTrue([z for _, z, _ in truth if z > min_height], "the drone never reached %.2f m" % min_height)
        landed = None
        while landed is None and time.monotonic() - tripped < land_within_s and not rospy.is_shutdown():
            recent = [(z, vz) for t, z, vz in truth if t > time.monotonic() - 0.5]
            if recent and all(z < 0.25 and abs(vz) < 0.05 for z, vz in recent):
                landed = time.monotonic()
            time.sleep(0.05)
        rospy.loginfo("safety states: %s", [s for _, s in safety])
        self.assertIsNotNone(landed, "not on the floor %.0f s after the failsafe; z = %.2f" % (land_within_s, truth[-1][1]))
        rospy.loginfo("failsafe '%s': on the floor %.1f s later", expect, landed - tripped)
        self.assertEqual(len(collisions), 0, "collisions: %s" % [c.with_ for c in collisions])
        self.assertEqual(len(resets), 0, "ardrone/reset was sent")


if __name__ == "__main__":
    rospy.init_node("drone_failsafe_check")
    rostest.rosrun("imav_launch", "drone_failsafe_check", DroneFailsafe)
