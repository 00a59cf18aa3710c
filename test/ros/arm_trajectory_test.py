#!/usr/bin/env python3
"""arm_trajectory: a follower that integrates the arm's and the extruder's commands ends with the
tool where the job ends and the job's filament pushed (the test's own UR5e DH kinematics)."""
import math
import os
import unittest

import rospkg
import rospy
import rostest
from nonplanar_slicer.msg import Toolpath, ToolpathSegment
from nonplanar_slicer.srv import Slice, SliceRequest
from trajectory_msgs.msg import JointTrajectory

PKG = "nonplanar_slicer"
OPTIONS = "layer_height_mm: 0.3\nfirst_layer_height_mm: 0.3\nperimeters: 2\ninfill_density_percent: 20\n"
BED = (0.3, -0.1, 0.0)  # the launch file's bed_pose: a translation
# UR5e, UR's published standard DH table: d, a, alpha (m, rad).
DH = [(0.1625, 0.0, math.pi / 2), (0.0, -0.425, 0.0), (0.0, -0.3922, 0.0),
      (0.1333, 0.0, math.pi / 2), (0.0997, 0.0, -math.pi / 2), (0.0996, 0.0, 0.0)]
TIP_IN_FLANGE = (0.06, 0.0, 0.15)  # the extruder's nozzle, 60 mm off the flange axis


def mat(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def tip_in_bed(q):
    """The nozzle tip (m, bed frame) and the tool axis (base frame) for joint angles q."""
    t = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    for angle, (d, a, alpha) in zip(q, DH):
        ct, st, ca, sa = math.cos(angle), math.sin(angle), math.cos(alpha), math.sin(alpha)
        t = mat(t, [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
    tip = [sum(t[i][k] * TIP_IN_FLANGE[k] for k in range(3)) + t[i][3] for i in range(3)]
    # The tip frame is the flange's turned by pi about x: its z axis is -z of the flange.
    axis = [-t[i][2] for i in range(3)]
    return [tip[i] - BED[i] for i in range(3)], axis


def follow(trajectory):
    """Integrates the joints' velocities from the first point on: on each span, the cubic that a
    joint_trajectory_controller runs between two points of positions and velocities has a
    quadratic velocity, which Simpson's rule integrates exactly."""
    q = list(trajectory.points[0].positions)
    for a, b in zip(trajectory.points, trajectory.points[1:]):
        h = (b.time_from_start - a.time_from_start).to_sec()
        for j in range(len(q)):
            p0, p1 = a.positions[j], b.positions[j]
            v0 = a.velocities[j] if a.velocities else 0.0
            v1 = b.velocities[j] if b.velocities else 0.0
            if not a.velocities:  # positions only: the controller runs a straight line
                q[j] += p1 - p0
                continue
            # Hermite cubic's velocity at the middle of the span.
            vm = 1.5 * (p1 - p0) / h - 0.25 * (v0 + v1)
            q[j] += h / 6.0 * (v0 + 4.0 * vm + v1)
    return q


class ArmTrajectoryTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/slice", timeout=60)
        model = os.path.join(rospkg.RosPack().get_path(PKG), "models", "quarter_sphere.stl")
        response = rospy.ServiceProxy("/slice", Slice)(
            SliceRequest(mesh_path=model, options_yaml=OPTIONS, gcode_path="arm.gcode", skip_markers=True))
        assert response.success, response.message
        cls.toolpath = rospy.wait_for_message("/slicer_node/toolpath", Toolpath, timeout=30)
        cls.arm = rospy.wait_for_message("/arm/arm_controller/command", JointTrajectory, timeout=300)
        cls.extruder = rospy.wait_for_message("/arm/extruder_controller/command", JointTrajectory, timeout=60)

    def test_commands_name_the_arms_joints_and_the_extruder(self):
        self.assertEqual(list(self.arm.joint_names), ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                                      "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"])
        self.assertEqual(list(self.extruder.joint_names), ["extruder"])
        self.assertEqual(len(self.arm.points), len(self.extruder.points))

    def test_times_increase_and_agree(self):
        times = [p.time_from_start.to_sec() for p in self.arm.points]
        self.assertTrue(all(b > a for a, b in zip(times, times[1:])), "a controller needs increasing times")
        for a, e in zip(self.arm.points, self.extruder.points):
            self.assertEqual(a.time_from_start, e.time_from_start)

    def test_follower_ends_at_the_jobs_last_pose(self):
        q = follow(self.arm)
        tip, axis = tip_in_bed(q)
        end = self.toolpath.segments[-1].end.position
        error = math.dist(tip, (end.x, end.y, end.z))
        rospy.loginfo("arm: %d points over %.1f s; follower ends %.3g m from the job's end",
                      len(self.arm.points), self.arm.points[-1].time_from_start.to_sec(), error)
        self.assertLess(error, 5e-5, "the follower's tip ends at %s, the job at %s" % (tip, end))
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, axis[2]))))
        self.assertLess(tilt, 0.5, "the tool ends %.3f deg off vertical" % tilt)

    def test_follower_pushes_the_jobs_filament(self):
        pushed = follow(self.extruder)[0] - self.extruder.points[0].positions[0]
        job = sum(s.extrusion for s in self.toolpath.segments if s.kind != ToolpathSegment.SET_POSITION)
        self.assertAlmostEqual(pushed, job, delta=1e-6 + 1e-6 * abs(job))


if __name__ == "__main__":
    rospy.init_node("arm_trajectory_test")
    rostest.rosrun(PKG, "arm_trajectory", ArmTrajectoryTest)
