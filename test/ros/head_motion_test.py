#!/usr/bin/env python3
"""Slices through slicer.launch and follows the nozzle tip in tf: it moves, and stays on the G-code's path."""
import os
import re
import shutil
import struct
import tempfile
import time
import unittest

import rospy
import rostest
import tf2_ros
from nonplanar_slicer.srv import Slice, SliceRequest
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage

PKG = "nonplanar_slicer"
MOVE = re.compile(r"^G[01]\b")


def write_box_stl(path, sx, sy, sz):
    """Writes a binary STL of an axis-aligned box with one corner at 0."""
    corners = [(x, y, z) for z in (0, sz) for y in (0, sy) for x in (0, sx)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", 12))
        for a, b, c, d in quads:
            for tri in ((a, b, c), (a, c, d)):
                f.write(struct.pack("<3f", 0.0, 0.0, 0.0))
                for i in tri:
                    f.write(struct.pack("<3f", *corners[i]))
                f.write(struct.pack("<H", 0))


def gcode_segments(path):
    """The G0/G1 moves of an absolute-XYZ G-code file as (from, to) points in mm."""
    pos = [0.0, 0.0, 0.0]
    segments = []
    with open(path) as f:
        for line in f:
            code = line.split(";", 1)[0].strip()
            if code.startswith("G28"):  # homing: the named axes (all when none) go to 0
                named = [w[0] for w in code.split()[1:] if w[0] in "XYZ"] or list("XYZ")
                for axis in named:
                    pos["XYZ".find(axis)] = 0.0
                continue
            if not MOVE.match(code):
                continue
            new = list(pos)
            for word in code.split()[1:]:
                axis = "XYZ".find(word[0])
                if axis >= 0:
                    new[axis] = float(word[1:])
            if new != pos:
                segments.append((tuple(pos), tuple(new)))
            pos = new
    return segments


def distance_to_segment(p, a, b):
    ab = [b[i] - a[i] for i in range(3)]
    ap = [p[i] - a[i] for i in range(3)]
    length2 = sum(v * v for v in ab)
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, sum(ab[i] * ap[i] for i in range(3)) / length2))
    return sum((ap[i] - t * ab[i]) ** 2 for i in range(3)) ** 0.5


class HeadMotionTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="nps_head_")
        self.static_children = set()
        rospy.Subscriber("/tf_static", TFMessage, self.on_static)
        self.buffer = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.buffer)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def on_static(self, msg):
        for t in msg.transforms:
            self.static_children.add((t.header.frame_id, t.child_frame_id))

    def tip_mm(self):
        t = self.buffer.lookup_transform("print_bed", "nozzle_tip", rospy.Time(0), rospy.Duration(5.0))
        v = t.transform.translation
        return (v.x * 1e3, v.y * 1e3, v.z * 1e3)

    def test_the_head_follows_the_gcode_in_tf(self):
        rospy.wait_for_service("/slice", timeout=60)
        state = rospy.wait_for_message("/joint_states", JointState, timeout=30)
        self.assertTrue({"x", "y", "z"} <= set(state.name), state.name)
        model = os.path.join(self.tmp, "box.stl")
        write_box_stl(model, 30.0, 20.0, 3.0)
        parked = self.tip_mm()
        response = rospy.ServiceProxy("/slice", Slice)(SliceRequest(mesh_path=model))
        self.assertTrue(response.success, response.message)
        segments = gcode_segments(response.gcode_path)
        self.assertGreater(len(segments), 100)
        # The head leaves its parking place once the job's playback reaches tf.
        deadline = time.time() + 5.0
        while self.tip_mm() == parked and time.time() < deadline:
            time.sleep(0.02)
        self.assertNotEqual(self.tip_mm(), parked, "the head stayed parked at %s mm" % (parked,))
        # Follow the tip for a few seconds of playback (20x the G-code's speed).
        samples = []
        deadline = time.time() + 4.0
        while time.time() < deadline:
            samples.append(self.tip_mm())
            time.sleep(0.1)
        distinct = {tuple(round(c, 1) for c in s) for s in samples}
        self.assertGreater(len(distinct), 5, "the head should move while the job plays: %s" % samples[:5])
        for s in samples:
            nearest = min(distance_to_segment(s, a, b) for a, b in segments)
            self.assertLess(nearest, 0.05, "tip at %s mm is %.3f mm off the G-code's path" % (s, nearest))
        # robot_state_publisher owns world -> print_bed (the bed moves on joint z): the slicer must
        # not publish a second parent for it.
        time.sleep(0.5)
        self.assertNotIn(("world", "print_bed"), self.static_children)
        self.assertIn(("print_bed", "part"), self.static_children)


if __name__ == "__main__":
    rospy.init_node("head_motion_test", anonymous=True)
    rostest.rosrun(PKG, "head_motion", HeadMotionTest)
