#!/usr/bin/env python3
"""Calls /slice on a running slicer_node: good requests slice like nps_slice, bad ones fail clearly."""
import filecmp
import math
import os
import shutil
import struct
import subprocess
import tempfile
import threading
import unittest

import rosgraph
import roslib.packages
import rospy
import rostest
from geometry_msgs.msg import Point
from nonplanar_slicer.msg import SlicePart
from nonplanar_slicer.srv import Slice, SliceRequest
from shape_msgs.msg import Mesh, MeshTriangle

PKG = "nonplanar_slicer"


def cube(size):
    """Returns the corners and counter-clockwise (seen from outside) triangles of a cube."""
    s = size
    corners = [(x, y, z) for z in (0, s) for y in (0, s) for x in (0, s)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    triangles = []
    for a, b, c, d in quads:
        triangles += [(a, b, c), (a, c, d)]
    return corners, triangles


def write_cube_stl(path, size_mm):
    """Writes a binary STL of an axis-aligned cube with edge 'size_mm' and one corner at 0."""
    corners, triangles = cube(size_mm)
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(triangles)))
        for tri in triangles:
            f.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            for i in tri:
                f.write(struct.pack("<3f", *corners[i]))
            f.write(struct.pack("<H", 0))


def t_part_mesh():
    """Returns a T as a shape_msgs/Mesh in metres: a 6 mm column 10 mm tall under a 24 x 24 x 3 mm
    cap overhanging it on all sides (two closed boxes overlapping by 1 mm)."""
    corners, triangles = cube(1.0)
    vertices, faces = [], []
    for lo, hi in (((9, 9, 0), (15, 15, 11)), ((0, 0, 10), (24, 24, 13))):
        base = len(vertices)
        vertices += [Point(*[(l + c * (h - l)) * 1e-3 for c, l, h in zip(corner, lo, hi)]) for corner in corners]
        faces += [MeshTriangle(vertex_indices=[base + i for i in tri]) for tri in triangles]
    return Mesh(vertices=vertices, triangles=faces)


class SliceServiceTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/slice", timeout=60)
        cls.slice = rospy.ServiceProxy("/slice", Slice)
        cls.output_dir = os.path.realpath(rospy.get_param("/slicer_node/output_dir"))
        cls.tmp = tempfile.mkdtemp(prefix="nps_rostest_")
        cls.cube = os.path.join(cls.tmp, "cube20.stl")
        write_cube_stl(cls.cube, 20.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def call(self, **fields):
        return self.slice(SliceRequest(**fields))

    def assert_print_order(self, gcode_path, *options):
        """The independent checker's replay: no move passes through material printed before it."""
        checker = roslib.packages.find_node(PKG, "nps_check")[0]
        out = subprocess.run([checker, "replay", gcode_path, "--profile", "ultimaker2"] + list(options),
                             check=True, capture_output=True, text=True).stdout
        self.assertTrue(out.startswith("order_violations=0 "), "print order of %s: %s" % (gcode_path, out))

    def assert_refused(self, response, *words):
        self.assertFalse(response.success, "expected a refusal, got success: %s" % response.message)
        for word in words:
            self.assertIn(word, response.message, "the message should name '%s'" % word)

    def test_mesh_path_alone_slices_like_the_cli(self):
        response = self.call(mesh_path=self.cube)
        self.assertTrue(response.success, response.message)
        self.assertTrue(response.job_id.startswith("job-"), response.job_id)
        self.assertGreater(response.layer_count, 0)
        self.assertTrue(os.path.isfile(response.gcode_path), response.gcode_path)
        self.assertTrue(os.path.realpath(response.gcode_path).startswith(self.output_dir + os.sep),
                        "%s is not below %s" % (response.gcode_path, self.output_dir))
        self.assertGreater(response.estimated_print_time, 0.0)
        self.assertGreater(response.filament_used, 0.0)
        # A 20 mm cube uses some metres of filament, not millimetres' worth of metres.
        self.assertLess(response.filament_used, 100.0)
        cli = roslib.packages.find_node(PKG, "nps_slice")[0]
        cli_out = os.path.join(self.tmp, "cli.gcode")
        subprocess.run([cli, self.cube, "-o", cli_out, "--profile", "ultimaker2", "--quiet"],
                       check=True, stdout=subprocess.DEVNULL)
        self.assertTrue(filecmp.cmp(response.gcode_path, cli_out, shallow=False),
                        "the service's G-code %s differs from nps_slice's %s" % (response.gcode_path, cli_out))
        self.assert_print_order(response.gcode_path)

    def test_surfaces_are_reported_in_si_units(self):
        # The bundled quarter sphere (80 x 40 x 40 mm) has one shallow cap on its top.
        model = os.path.join(roslib.packages.get_pkg_dir(PKG), "models", "quarter_sphere.stl")
        response = self.call(mesh_path=model)
        self.assertTrue(response.success, response.message)
        # Printed nonplanar: whole, or clipped where the head cannot reach (the rim, or all but
        # its flattest part with the Ultimaker 2's 8 degree head).
        printed = [s for s in response.surfaces if s.verdict in ("accepted", "clipped")]
        self.assertTrue(printed, "expected a surface printed nonplanar, got %s" % response.surfaces)
        top = printed[0]
        self.assertAlmostEqual(top.z_max, 0.040, delta=0.001)  # m
        self.assertGreater(top.z_min, 0.030)
        self.assertGreater(top.area, 1e-4)  # m^2: a few hundred mm^2
        self.assertLess(top.area, 1e-3)
        self.assertLess(top.max_slope, math.radians(20.0) + 1e-6)  # rad
        self.assertGreater(top.max_slope, 0.0)

    def test_shape_msgs_mesh_in_metres_slices_like_the_same_stl_in_mm(self):
        corners, triangles = cube(0.02)
        mesh = Mesh(vertices=[Point(*c) for c in corners],
                    triangles=[MeshTriangle(vertex_indices=list(t)) for t in triangles])
        from_msg = self.call(mesh=mesh, gcode_path="from_msg.gcode")
        self.assertTrue(from_msg.success, from_msg.message)
        from_file = self.call(mesh_path=self.cube, gcode_path="from_file.gcode")
        self.assertTrue(from_file.success, from_file.message)
        self.assertEqual(from_msg.layer_count, from_file.layer_count)
        self.assert_print_order(from_msg.gcode_path)
        self.assertTrue(filecmp.cmp(from_msg.gcode_path, from_file.gcode_path, shallow=False),
                        "a 0.02 m cube as shape_msgs/Mesh should slice like the 20 mm cube STL")
        broken = Mesh(vertices=mesh.vertices, triangles=[MeshTriangle(vertex_indices=[0, 1, 99])])
        self.assert_refused(self.call(mesh=broken), "vertex 99")
        self.assert_refused(self.call(), "no triangles")

    def test_concurrent_requests_are_each_served_like_a_single_one(self):
        # The node queues jobs (one at a time); callers that ask at once must each get their own
        # correct answer, and a bad request among them must not disturb the others.
        jobs = {"a": "layer_height_mm: 0.2", "b": "layer_height_mm: 0.3", "c": "infill_density_percent: 40",
                "d": "layer_height_mm: 0.25"}
        alone = {}
        for name, options in jobs.items():
            response = self.call(mesh_path=self.cube, options_yaml=options, gcode_path="alone_%s.gcode" % name)
            self.assertTrue(response.success, response.message)
            alone[name] = response.gcode_path
        replies = {}

        def ask(name, **fields):
            proxy = rospy.ServiceProxy("/slice", Slice)  # a connection of its own per caller
            replies[name] = proxy(SliceRequest(**fields))

        threads = [threading.Thread(target=ask, args=(name,),
                                    kwargs=dict(mesh_path=self.cube, options_yaml=options,
                                                gcode_path="together_%s.gcode" % name))
                   for name, options in jobs.items()]
        threads.append(threading.Thread(target=ask, args=("bad",),
                                        kwargs=dict(mesh_path=self.cube, options_yaml="layer_height_mm: 7")))
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=240)
        self.assertEqual(set(replies), set(jobs) | {"bad"})
        self.assert_refused(replies["bad"], "layer_height_mm")
        self.assertEqual(len({r.job_id for r in replies.values()}), len(replies), "job ids must differ")
        for name in jobs:
            self.assertTrue(replies[name].success, replies[name].message)
            self.assertTrue(filecmp.cmp(replies[name].gcode_path, alone[name], shallow=False),
                            "job %s asked together with others differs from the same job alone" % name)

    def test_several_parts_print_together_like_the_cli(self):
        placed = SlicePart(mesh_path=self.cube)
        placed.pose.position.x = 0.030  # m: the part's corner goes to x = y = 30 mm
        placed.pose.position.y = 0.030
        placed.pose.orientation.w = 1.0
        response = self.call(parts=[SlicePart(mesh_path=self.cube), placed], profile="ultimaker2")
        self.assertTrue(response.success, response.message)
        self.assertIn("2 parts printed together", response.message)
        cli = roslib.packages.find_node(PKG, "nps_slice")[0]
        cli_out = os.path.join(self.tmp, "cli_parts.gcode")
        subprocess.run([cli, self.cube, self.cube, "--set", "center_on_bed=false", "--set", "translation_mm=[30,30,0]",
                        "-o", cli_out, "--profile", "ultimaker2", "--quiet"], check=True, stdout=subprocess.DEVNULL)
        self.assertTrue(filecmp.cmp(response.gcode_path, cli_out, shallow=False),
                        "the service's G-code %s differs from nps_slice's %s" % (response.gcode_path, cli_out))
        # Two parts in one place, or parts beside a mesh_path, are refused.
        self.assert_refused(self.call(parts=[placed, placed]), "overlap", self.cube)
        self.assert_refused(self.call(mesh_path=self.cube, parts=[placed]), "parts")

    def test_support_off_says_what_prints_on_air_and_support_on_supports_it(self):
        off = self.call(mesh=t_part_mesh(), gcode_path="t_off.gcode")
        self.assertTrue(off.success, off.message)
        for words in ("support: ", "mm2 of the part overhang", "starting at layer", "set support: everywhere"):
            self.assertIn(words, off.message, "support is off and the T's cap prints on air")
        on = self.call(mesh=t_part_mesh(), gcode_path="t_on.gcode", options_yaml="support: everywhere")
        self.assertTrue(on.success, on.message)
        self.assertIn("get support (everywhere)", on.message)
        with open(on.gcode_path) as f:
            self.assertIn(";TYPE:Support material", f.read())

    def test_bad_requests_fail_with_a_message_and_the_node_keeps_serving(self):
        missing = os.path.join(self.tmp, "no_such_part.stl")
        self.assert_refused(self.call(mesh_path=missing), "no_such_part.stl")
        garbage = os.path.join(self.tmp, "garbage.stl")
        with open(garbage, "wb") as f:
            f.write(b"this is no mesh at all\n" * 3)
        self.assert_refused(self.call(mesh_path=garbage), "garbage.stl")
        self.assert_refused(self.call(mesh_path=self.cube, profile="no_such_profile"), "no_such_profile")
        self.assert_refused(self.call(mesh_path=self.cube, options_yaml="layer_height_mm: -1"), "layer_height_mm")
        self.assert_refused(self.call(mesh_path=self.cube, gcode_path="/etc/x.gcode"), "/etc/x.gcode")
        self.assert_refused(self.call(mesh_path=self.cube, gcode_path="../escape.gcode"), "outside")
        self.assertFalse(os.path.exists("/etc/x.gcode"))
        response = self.call(mesh_path=self.cube, gcode_path="sub/after_errors.gcode",
                             options_yaml="layer_height_mm: 0.3")
        self.assertTrue(response.success, response.message)
        self.assertEqual(response.gcode_path, os.path.join(self.output_dir, "sub", "after_errors.gcode"))
        self.assertTrue(os.path.isfile(response.gcode_path))


if __name__ == "__main__":
    rospy.init_node("slice_service_test", anonymous=True)
    rostest.rosrun(PKG, "slice_service", SliceServiceTest)
