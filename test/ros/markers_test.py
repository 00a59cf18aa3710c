#!/usr/bin/env python3
"""Slices a tilted box through /slice and checks the latched toolpath markers against the G-code."""
import math
import os
import shutil
import struct
import tempfile
import threading
import unittest

import rospy
import rostest
from nonplanar_slicer.srv import Slice, SliceRequest
from visualization_msgs.msg import Marker, MarkerArray

PKG = "nonplanar_slicer"
TOPIC = "/slicer_node/toolpath_markers"
TOL_M = 2e-6


def write_tilted_box_stl(path, size_mm=40.0, height_mm=10.0, tilt_deg=5.0):
    """Writes a binary STL (12 facets) of a box whose top rises by tilt_deg along +x."""
    s = size_mm
    rise = math.tan(math.radians(tilt_deg))
    corners = []
    for top in (False, True):
        for y in (0.0, s):
            for x in (0.0, s):
                corners.append((x, y, height_mm + x * rise if top else 0.0))
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    triangles = []
    for a, b, c, d in quads:
        triangles += [(a, b, c), (a, c, d)]
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(triangles)))
        for tri in triangles:
            a, b, c = (corners[i] for i in tri)
            u = [b[k] - a[k] for k in range(3)]
            v = [c[k] - a[k] for k in range(3)]
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            length = math.sqrt(sum(x * x for x in n)) or 1.0
            f.write(struct.pack("<3f", *(x / length for x in n)))
            for i in tri:
                f.write(struct.pack("<3f", *corners[i]))
            f.write(struct.pack("<H", 0))


def nonplanar_top_gcode_points(path):
    """XYZ (mm) endpoints of extruding G1 moves under ;TYPE:Top solid infill off the layer's Z."""
    points = []
    pos = {"X": 0.0, "Y": 0.0, "Z": 0.0}
    layer_z = None
    kind = None
    with open(path) as f:
        for raw in f:
            line = raw.strip()
            if line.startswith(";Z:"):
                layer_z = float(line[3:])
                continue
            if line.startswith(";TYPE:"):
                kind = line[6:]
                continue
            code = line.split(";", 1)[0].split()
            if not code or code[0] not in ("G0", "G1"):
                continue
            words = {w[0]: float(w[1:]) for w in code[1:] if w[0] in "XYZEF"}
            for axis in "XYZ":
                if axis in words:
                    pos[axis] = words[axis]
            if code[0] != "G1" or "E" not in words or not ("X" in words or "Y" in words):
                continue
            if kind == "Top solid infill" and layer_z is not None and abs(pos["Z"] - layer_z) > 1e-4:
                points.append((pos["X"], pos["Y"], pos["Z"]))
    return points


class MarkersTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/slice", timeout=60)
        cls.tmp = tempfile.mkdtemp(prefix="nps_markers_")
        cls.stl = os.path.join(cls.tmp, "tilted_box.stl")
        write_tilted_box_stl(cls.stl)
        cls.messages = []
        cls.cond = threading.Condition()
        cls.sub = rospy.Subscriber(TOPIC, MarkerArray, cls.on_markers, queue_size=10)
        cls.response = rospy.ServiceProxy("/slice", Slice)(SliceRequest(mesh_path=cls.stl))
        cls.markers = cls.wait_for_slice_markers()

    @classmethod
    def on_markers(cls, msg):
        with cls.cond:
            cls.messages.append(msg)
            cls.cond.notify_all()

    @classmethod
    def wait_for_slice_markers(cls):
        """The first array that holds more than the DELETEALL (latched, so it arrives)."""
        deadline = rospy.Time.now() + rospy.Duration(60)
        with cls.cond:
            while not rospy.is_shutdown() and rospy.Time.now() < deadline:
                for msg in cls.messages:
                    if len(msg.markers) > 1:
                        return msg
                cls.cond.wait(0.5)
        return None

    @classmethod
    def tearDownClass(cls):
        cls.sub.unregister()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_slice_succeeded(self):
        self.assertTrue(self.response.success, self.response.message)
        self.assertTrue(os.path.isfile(self.response.gcode_path))

    def test_first_marker_deletes_all(self):
        self.assertIsNotNone(self.markers, "no markers on " + TOPIC)
        self.assertEqual(self.markers.markers[0].action, Marker.DELETEALL)

    def test_frame_and_namespaces(self):
        self.assertIsNotNone(self.markers)
        for m in self.markers.markers[1:]:
            self.assertEqual(m.header.frame_id, "print_bed")
            self.assertEqual(m.action, Marker.ADD)
        namespaces = {m.ns for m in self.markers.markers[1:]}
        self.assertIn("nonplanar_top", namespaces)
        self.assertIn("external_perimeter", namespaces)
        self.assertIn("surfaces", namespaces)
        for m in self.markers.markers[1:]:
            if m.type == Marker.LINE_LIST:
                self.assertEqual(len(m.points) % 2, 0, m.ns)
            if m.ns != "surfaces" and m.ns != "travel":
                self.assertGreater(m.scale.x, 1e-4, m.ns)   # line width in m, not mm
                self.assertLess(m.scale.x, 2e-3, m.ns)

    def test_printed_volume_cubes_lie_where_the_part_is_printed(self):
        self.assertIsNotNone(self.markers)
        volumes = [m for m in self.markers.markers if m.ns == "printed_volume"]
        self.assertEqual(len(volumes), 1, "expected one printed_volume marker")
        cubes = volumes[0]
        self.assertEqual(cubes.type, Marker.CUBE_LIST)
        self.assertGreater(len(cubes.points), 10)
        edge = cubes.scale.x
        self.assertGreater(edge, 1e-4)  # metres: about 1 mm
        self.assertLess(edge, 5e-3)
        top = nonplanar_top_gcode_points(self.response.gcode_path)
        lo = [min(p[i] for p in top) / 1000.0 for i in range(3)]
        hi = [max(p[i] for p in top) / 1000.0 for i in range(3)]
        margin = edge + 0.001  # a cube, and the perimeters beyond the top's infill
        for c in cubes.points:
            for i, v in enumerate((c.x, c.y)):
                self.assertGreater(v, lo[i] - margin, "cube at %s is off the part" % c)
                self.assertLess(v, hi[i] + margin, "cube at %s is off the part" % c)
            self.assertLess(c.z, hi[2] + edge, "cube at %s is above the part's top" % c)
        # The head review sees the material up to the top shells.
        self.assertGreater(max(c.z for c in cubes.points) + edge, hi[2] - 0.001)

    def test_nonplanar_top_matches_gcode(self):
        self.assertIsNotNone(self.markers)
        cell = 1e-5
        grid = {}
        count = 0
        for m in self.markers.markers:
            if m.ns != "nonplanar_top":
                continue
            for p in m.points:
                key = (int(math.floor(p.x / cell)), int(math.floor(p.y / cell)), int(math.floor(p.z / cell)))
                grid.setdefault(key, []).append((p.x, p.y, p.z))
                count += 1
        self.assertGreater(count, 0)
        gcode_points = nonplanar_top_gcode_points(self.response.gcode_path)
        self.assertGreater(len(gcode_points), 10, "no nonplanar top moves in the G-code")
        missing = []
        for x, y, z in gcode_points:
            q = (x / 1000.0, y / 1000.0, z / 1000.0)
            k = [int(math.floor(v / cell)) for v in q]
            found = False
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        for p in grid.get((k[0] + dx, k[1] + dy, k[2] + dz), ()):
                            if math.dist(p, q) <= TOL_M:
                                found = True
                                break
                        if found:
                            break
                    if found:
                        break
                if found:
                    break
            if not found:
                missing.append((x, y, z))
        self.assertEqual(missing[:10], [], "%d of %d G-code points have no marker point" % (len(missing), len(gcode_points)))


if __name__ == "__main__":
    rospy.init_node("markers_test")
    rostest.rosrun(PKG, "markers", MarkersTest)
