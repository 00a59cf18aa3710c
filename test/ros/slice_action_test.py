#!/usr/bin/env python3
"""Drives /slice_action on a running slicer_node: feedback, success, cancellation and bad goals."""
import os
import threading
import unittest

import actionlib
import rospkg
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from nonplanar_slicer.msg import SliceAction, SliceGoal

PKG = "nonplanar_slicer"


def package_model(name):
    """Returns the path of a bundled model: through rospkg, else relative to this file."""
    try:
        path = os.path.join(rospkg.RosPack().get_path(PKG), "models", name)
        if os.path.isfile(path):
            return path
    except rospkg.ResourceNotFound:
        pass
    return os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "models", name)


class SliceActionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client = actionlib.SimpleActionClient("/slice_action", SliceAction)
        if not cls.client.wait_for_server(rospy.Duration(60)):
            raise RuntimeError("/slice_action did not come up")
        cls.output_dir = os.path.realpath(rospy.get_param("/slicer_node/output_dir"))
        cls.model = package_model("quarter_sphere.stl")

    def test_goal_reports_progress_and_succeeds(self):
        feedback = []
        goal = SliceGoal(mesh_path=self.model, gcode_path="action_ok.gcode")
        self.client.send_goal(goal, feedback_cb=lambda f: feedback.append((f.stage, f.fraction, f.layer)))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120)))
        rospy.sleep(0.5)  # feedback published just before the result may arrive just after it
        result = self.client.get_result()
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, result.message)
        self.assertTrue(result.success, result.message)
        self.assertGreater(result.layer_count, 0)
        self.assertTrue(os.path.isfile(result.gcode_path), result.gcode_path)
        self.assertTrue(result.job_id.startswith("job-"))
        fractions = [f for _, f, _ in feedback]
        self.assertTrue(fractions, "no feedback")
        for earlier, later in zip(fractions, fractions[1:]):
            self.assertLessEqual(earlier, later, "fraction went back: %s" % fractions)
        self.assertGreaterEqual(fractions[-1], 0.95, fractions)
        self.assertLessEqual(fractions[-1], 1.0)
        stages = {s for s, _, _ in feedback}
        self.assertGreaterEqual(len(stages), 3, stages)

    def test_cancel_after_first_feedback_is_preempted_and_writes_nothing(self):
        gcode_path = os.path.join(self.output_dir, "action_cancelled.gcode")
        for path in (gcode_path, gcode_path + ".part"):
            if os.path.exists(path):
                os.remove(path)
        first_feedback = threading.Event()
        goal = SliceGoal(mesh_path=self.model, gcode_path=gcode_path,
                         options_yaml="layer_height_mm: 0.05")  # a long job (~2 s)
        self.client.send_goal(goal, feedback_cb=lambda f: first_feedback.set())
        self.assertTrue(first_feedback.wait(60), "no feedback")
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120)))
        result = self.client.get_result()
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED,
                         GoalStatus.to_string(self.client.get_state()))
        self.assertFalse(result.success)
        self.assertEqual(result.message, "cancelled")
        self.assertFalse(os.path.exists(gcode_path), gcode_path)
        self.assertFalse(os.path.exists(gcode_path + ".part"), gcode_path + ".part")
        leftovers = [n for n in os.listdir(self.output_dir) if n.endswith(".part")]
        self.assertEqual(leftovers, [])

    def test_missing_file_is_aborted_with_its_name(self):
        missing = "/nonexistent/no_such_model.stl"
        self.client.send_goal(SliceGoal(mesh_path=missing))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60)))
        result = self.client.get_result()
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED,
                         GoalStatus.to_string(self.client.get_state()))
        self.assertFalse(result.success)
        self.assertIn("no_such_model.stl", result.message)


if __name__ == "__main__":
    rospy.init_node("slice_action_test")
    rostest.rosrun(PKG, "slice_action", SliceActionTest)
