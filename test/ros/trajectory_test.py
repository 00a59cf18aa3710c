#!/usr/bin/env python3
"""toolpath_to_trajectory: the joint trajectory puts the URDF's nozzle tip on every toolpath segment, on time."""
import math
import os
import unittest
import xml.etree.ElementTree as ET

import rospkg
import rospy
import rostest
from nonplanar_slicer.msg import Toolpath, ToolpathSegment
from nonplanar_slicer.srv import Slice, SliceRequest
from trajectory_msgs.msg import JointTrajectory

PKG = "nonplanar_slicer"
OPTIONS = "layer_height_mm: 0.3\nfirst_layer_height_mm: 0.3\nperimeters: 2\ninfill_density_percent: 20\n"


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def apply(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(m):
    return [[m[j][i] for j in range(3)] for i in range(3)]


def rotation(rpy):
    """URDF's fixed-axis roll, pitch, yaw: Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    rx = [[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]]
    ry = [[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]]
    rz = [[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]]
    return matmul(rz, matmul(ry, rx))


class UrdfChain:
    """Forward kinematics of a URDF of fixed and prismatic joints (mimic joints follow theirs)."""

    def __init__(self, text):
        self.joints = {}  # child link -> joint
        for joint in ET.fromstring(text).findall("joint"):
            origin = joint.find("origin")
            xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()] if origin is not None else [0, 0, 0]
            rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()] if origin is not None else [0, 0, 0]
            axis = joint.find("axis")
            mimic = joint.find("mimic")
            self.joints[joint.find("child").get("link")] = dict(
                name=joint.get("name"), type=joint.get("type"), parent=joint.find("parent").get("link"),
                xyz=xyz, rot=rotation(rpy),
                axis=[float(v) for v in (axis.get("xyz") if axis is not None else "1 0 0").split()],
                mimic=None if mimic is None else (mimic.get("joint"), float(mimic.get("multiplier", "1")),
                                                  float(mimic.get("offset", "0"))))

    def pose(self, link, values):
        """Rotation and position of 'link' in the root frame for joint 'values' (name -> m)."""
        rot, pos = [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0.0, 0.0, 0.0]
        while link in self.joints:
            joint = self.joints[link]
            value = 0.0
            if joint["type"] == "prismatic":
                if joint["mimic"]:
                    name, multiplier, shift = joint["mimic"]
                    value = multiplier * values[name] + shift
                else:
                    value = values[joint["name"]]
            # parent <- joint frame (origin), then the motion along the axis, in the joint frame
            local = [o + a * value for o, a in zip(pos, joint["axis"])]
            pos = [x + r for x, r in zip(joint["xyz"], apply(joint["rot"], local))]
            rot = matmul(joint["rot"], rot)
            link = joint["parent"]
        return rot, pos

    def tip_in_bed(self, values):
        bed_rot, bed_pos = self.pose("print_bed", values)
        _, tip_pos = self.pose("nozzle_tip", values)
        return apply(transpose(bed_rot), [t - b for t, b in zip(tip_pos, bed_pos)])


def farthest(a, b):
    return max(abs(x - y) for x, y in zip(a, b))


def segment_duration(segment, start):
    """The time a segment takes at its feed rate: its length, or the filament it moves alone."""
    end = segment.end.position
    if segment.kind in (ToolpathSegment.EXTRUDE, ToolpathSegment.TRAVEL):
        length = math.dist((start.x, start.y, start.z), (end.x, end.y, end.z))
    else:
        length = abs(segment.extrusion)
    return length / segment.feed_rate if length > 0 else 0.0


class TrajectoryTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/slice", timeout=60)
        model = os.path.join(rospkg.RosPack().get_path(PKG), "models", "quarter_sphere.stl")
        response = rospy.ServiceProxy("/slice", Slice)(
            SliceRequest(mesh_path=model, options_yaml=OPTIONS, gcode_path="trajectory.gcode", skip_markers=True))
        assert response.success, response.message
        cls.toolpath = rospy.wait_for_message("/slicer_node/toolpath", Toolpath, timeout=30)
        assert cls.toolpath.job_id == response.job_id
        cls.trajectory = rospy.wait_for_message("/joint_trajectory", JointTrajectory, timeout=60)
        cls.chain = UrdfChain(rospy.get_param("/robot_description"))

    def test_drives_the_printers_xyz_joints(self):
        self.assertEqual(list(self.trajectory.joint_names), ["x", "y", "z"])
        for point in self.trajectory.points:
            self.assertEqual(len(point.positions), 3)

    def test_one_point_per_timed_segment(self):
        timed = 0
        start = self.toolpath.start
        for segment in self.toolpath.segments:
            if segment.kind != ToolpathSegment.SET_POSITION and segment_duration(segment, start) > 0:
                timed += 1
            start = segment.end.position
        self.assertEqual(len(self.trajectory.points), timed + 1, "a start point, then one per segment that takes time")

    def test_the_urdf_tip_follows_the_toolpath_on_time(self):
        points = iter(self.trajectory.points)
        first = next(points)
        names = self.trajectory.joint_names
        tip = self.chain.tip_in_bed(dict(zip(names, first.positions)))
        start = self.toolpath.start
        self.assertLess(farthest(tip, [start.x, start.y, start.z]), 1e-6, "the first point is the start")
        self.assertEqual(first.time_from_start.to_sec(), 0.0)
        time = 0.0
        worst_position = worst_time = 0.0
        for segment in self.toolpath.segments:
            duration = segment_duration(segment, start) if segment.kind != ToolpathSegment.SET_POSITION else 0.0
            start = segment.end.position
            if duration <= 0:
                continue
            time += duration
            point = next(points)
            where = "segment of G-code line %d" % segment.gcode_line
            tip = self.chain.tip_in_bed(dict(zip(names, point.positions)))
            error = farthest(tip, [start.x, start.y, start.z])
            worst_position = max(worst_position, error)
            self.assertLess(error, 1e-6, "%s: the tip is at %s, the toolpath says %s" % (where, tip, start))
            time_error = abs(point.time_from_start.to_sec() - time)
            worst_time = max(worst_time, time_error)
            # ROS durations hold whole nanoseconds.
            self.assertLess(time_error, 1e-6 + 1e-9 * time, "%s: at %.9f s, expected %.9f s" %
                            (where, point.time_from_start.to_sec(), time))
        rospy.loginfo("trajectory: %d points over %.1f s; worst tip error %.3g m, worst time error %.3g s",
                      len(self.trajectory.points), time, worst_position, worst_time)

    def test_time_strictly_increases(self):
        times = [p.time_from_start.to_sec() for p in self.trajectory.points]
        self.assertTrue(all(b > a for a, b in zip(times, times[1:])), "a controller needs increasing times")


if __name__ == "__main__":
    rospy.init_node("trajectory_test")
    rostest.rosrun(PKG, "trajectory", TrajectoryTest)
