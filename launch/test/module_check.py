#!/usr/bin/python3
"""A module of the running stack is stopped, restarted or faulted; the process monitor must flag it
in time, and the mission must react to the monitor as its policy says.

Private parameters:
  module (detector): the module acted on, by name;
  action: stop (its ~stop at stop_at_s of sim time), restart (~stop, then ~start restart_after_s
          later), or fault (nothing: the launch gave it ~fault and ~fault_at, which is fault_at_s);
  stop_at_s (6.0), restart_after_s (0.3), fault_at_s;
  flag_within_s (0.5): sim seconds from the act (or the fault) to the monitor's ERROR for the module
          on modules/health; flag_text: a piece of the monitor's message that must be in it;
  wait_for_mission (true): then the mission's result JSON (result_file, timeout_s) is judged as in
          mission_result_check.py (expect_success, expect_reason, expect_crossed, max_collisions,
          expect_decisions: pieces of text, each of which some decision must hold).
  restart only, hover_s (the mission's hover_before_land_s, 2.0) and recover_s (its recover_s,
          1.0): the test's service calls run on the wall clock while the simulator runs several
          times faster, so when the module is healthy again is measured, not chosen. The mission
          resumes once every module has been healthy for recover_s: that moment (the monitor's
          first OK plus recover_s) more than policy_margin_s (0.2) before the hover ends: the
          mission must resume, and the expect_* parameters hold; more than that after: it must
          have landed (module_unhealthy, no collision); in between, either.
"""
import json
import os
import time
import unittest

import rospy
import rostest
from imav_msgs.msg import MissionState, ModuleAlive, ModuleHealth, StackHealth
from std_srvs.srv import Trigger


class ModuleCheck(unittest.TestCase):
    def setUp(self):
        self.health = []  # (stamp, {module: (level, message)})
        self.alive = []   # (stamp, module, state)
        self.done = False
        rospy.Subscriber("modules/health", StackHealth, self.on_health, queue_size=100)
        rospy.Subscriber("modules/alive", ModuleAlive, self.on_alive, queue_size=1000)
        rospy.Subscriber("mission/state", MissionState, self.on_state, queue_size=10)

    def on_health(self, msg):
        self.health.append((msg.header.stamp.to_sec(), {m.module: (m.level, m.message) for m in msg.modules}))

    def on_alive(self, msg):
        self.alive.append((msg.header.stamp.to_sec(), "/" + msg.module.lstrip("/"), msg.state))

    def stopped_at(self, module, since):
        """The stamp of the module's first STOPPED alive signal from `since` on: a module says its
        change of state at once, so this is the moment it stopped, in the stack's clock."""
        for stamp, m, state in self.alive:
            if m == module and state == ModuleAlive.STOPPED and stamp >= since - 1e-9:
                return stamp
        return None

    def on_state(self, msg):
        if msg.state == "done":
            self.done = True

    def wait(self, condition, timeout_s, what):
        deadline = time.monotonic() + timeout_s
        while not condition() and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.01)
        self.assertTrue(condition(), "%s within %.0f wall s" % (what, timeout_s))

    def call(self, service):
        rospy.wait_for_service(service, timeout=30)
        reply = rospy.ServiceProxy(service, Trigger)()
        self.assertTrue(reply.success, "%s: %s" % (service, reply.message))

    def first_flag(self, module, since):
        for stamp, modules in self.health:
            level, message = modules.get(module, (None, ""))
            if stamp >= since - 1e-9 and level == ModuleHealth.ERROR:
                return stamp, message
        return None

    def test_module(self):
        module = "/" + rospy.get_param("~module", "detector").lstrip("/")
        action = rospy.get_param("~action")
        timeout_s = rospy.get_param("~timeout_s", 200.0)
        within = rospy.get_param("~flag_within_s", 0.5)
        self.wait(lambda: rospy.get_time() > 0.0, 60.0, "the simulator's clock")
        healthy_at = hover_end = margin = resume_at = None
        if action in ("stop", "restart"):
            stop_at = rospy.get_param("~stop_at_s", 6.0)
            self.wait(lambda: rospy.get_time() >= stop_at, 120.0, "sim time %.1f s" % stop_at)
            # The service call runs on the wall clock while the simulation runs several times faster:
            # the flag's delay counts from the moment the module says it stopped.
            asked = rospy.get_time()
            self.call(module + "/stop")
            self.wait(lambda: self.stopped_at(module, asked) is not None, 30.0, "%s's STOPPED alive signal" % module)
            acted = self.stopped_at(module, asked)
        elif action == "fault":
            acted = rospy.get_param("~fault_at_s")
        else:
            self.fail("~action must be stop, restart or fault, got %r" % action)
        self.wait(lambda: self.first_flag(module, acted) is not None, 60.0,
                  "the monitor's ERROR for %s after t = %.3f s" % (module, acted))
        stamp, message = self.first_flag(module, acted)
        rospy.loginfo("%s flagged at t = %.3f s, %.3f s after t = %.3f s: %s", module, stamp, stamp - acted, acted,
                      message)
        self.assertLessEqual(stamp - acted, within, "flagged %.3f s after the act: %s" % (stamp - acted, message))
        self.assertIn(rospy.get_param("~flag_text", ""), message)
        if action == "restart":
            restart_at = acted + rospy.get_param("~restart_after_s", 0.3)
            self.wait(lambda: rospy.get_time() >= restart_at, 60.0, "sim time %.2f s" % restart_at)
            self.call(module + "/start")
            self.wait(lambda: self.health and self.health[-1][1].get(module, (None,))[0] == ModuleHealth.OK, 30.0,
                      "%s healthy again" % module)
            healthy_at = next(t for t, m in self.health if t > stamp and m.get(module, (None,))[0] == ModuleHealth.OK)
            hover_end = stamp + rospy.get_param("~hover_s", 2.0)
            margin = rospy.get_param("~policy_margin_s", 0.2)
            resume_at = healthy_at + rospy.get_param("~recover_s", 1.0)
            rospy.loginfo("%s healthy again at t = %.3f s, so the mission may resume at t = %.3f s; the hover ends "
                          "at t = %.3f s", module, healthy_at, resume_at, hover_end)
        if not rospy.get_param("~wait_for_mission", True):
            return
        self.wait(lambda: self.done, timeout_s, "the end of the mission")
        with open(rospy.get_param("~result_file")) as f:
            result = json.load(f)
        decisions = "\n".join("  %7.2f %-20s %s" % (d["t"], d["state"], d["text"]) for d in result["decisions"])
        context = "\nresult: %s\ndecisions:\n%s" % (
            json.dumps({k: v for k, v in result.items() if k != "decisions"}), decisions)
        rospy.loginfo(context)
        expect = {k: rospy.get_param("~expect_" + k) for k in ("success", "reason", "crossed")
                  if rospy.has_param("~expect_" + k)}
        expect_decisions = rospy.get_param("~expect_decisions", [])
        if action == "restart" and resume_at > hover_end - margin:
            if resume_at < hover_end + margin and result["success"]:
                pass  # at the edge: resuming is right too
            else:  # too late to resume: the policy lands
                expect = {"success": False, "reason": "module_unhealthy", "crossed": False}
                expect_decisions = ["the process monitor reports " + module, "landing"]
            context += "\n(%s healthy again at t = %.3f s, resumable at t = %.3f s, the hover ended at t = %.3f s)" % (
                module, healthy_at, resume_at, hover_end)
        for key, value in expect.items():
            self.assertEqual(result[key], value, key + context)
        self.assertLessEqual(result["collisions"], rospy.get_param("~max_collisions", 0), "collisions" + context)
        for text in expect_decisions:
            self.assertTrue(any(text in d["text"] for d in result["decisions"]), "no decision says %r%s" % (text, context))


if __name__ == "__main__":
    rospy.init_node("module_check")
    rostest.rosrun("imav_launch", "module_check", ModuleCheck)
