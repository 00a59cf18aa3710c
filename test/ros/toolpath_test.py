#!/usr/bin/env python3
"""The toolpath message of /slice: rebuilt move by move from the G-code file the job wrote."""
import math
import os
import unittest

import actionlib
import rospkg
import rospy
import rostest
import yaml
from nonplanar_slicer.msg import SliceAction, SliceGoal, Toolpath, ToolpathSegment
from nonplanar_slicer.srv import Slice, SliceRequest

PKG = "nonplanar_slicer"
# Small layers of the bundled quarter sphere: planar layers, a nonplanar top, travels, retracts.
OPTIONS = "layer_height_mm: 0.3\nfirst_layer_height_mm: 0.3\nperimeters: 2\ninfill_density_percent: 20\n"
ROLES = {
    "External perimeter": ToolpathSegment.ROLE_EXTERNAL_PERIMETER,
    "Perimeter": ToolpathSegment.ROLE_PERIMETER,
    "Gap fill": ToolpathSegment.ROLE_GAP_FILL,
    "Internal infill": ToolpathSegment.ROLE_INTERNAL_INFILL,
    "Solid infill": ToolpathSegment.ROLE_SOLID_INFILL,
    "Top solid infill": ToolpathSegment.ROLE_TOP_SOLID_INFILL,
    "Skirt/Brim": ToolpathSegment.ROLE_SKIRT_BRIM,
    "Ironing": ToolpathSegment.ROLE_IRONING,
    "Bridge infill": ToolpathSegment.ROLE_BRIDGE_INFILL,
    "Overhang perimeter": ToolpathSegment.ROLE_OVERHANG_PERIMETER,
    "Support material": ToolpathSegment.ROLE_SUPPORT_MATERIAL,
    "Support material interface": ToolpathSegment.ROLE_SUPPORT_INTERFACE,
}


def parse_gcode(path):
    """Returns every G0/G1 move of the file as a dict (mm, mm/s), with the comments in force.

    Marlin semantics: G90/G91 set all axes absolute/relative, M82/M83 E alone; G92 sets the
    position without moving; G28 homes the named axes (all without any) to 0; F is mm/min and stays.
    """
    pos = [0.0, 0.0, 0.0]
    e_register = 0.0
    relative_xyz = False
    relative_e = False
    feed = 25.0  # Marlin's default feed rate, mm/s, before any F
    context = {"type": None, "width": 0.0, "height": 0.0, "layer": -1, "surface": -1, "depth": 0.0}
    moves = []
    resets = []  # (line, position) where G28/G92 set an axis
    with open(path) as f:
        for number, raw in enumerate(f, start=1):
            code, _, comment = raw.partition(";")
            comment = comment.strip()
            if comment == "LAYER_CHANGE":
                context["layer"] += 1
            elif comment.startswith("TYPE:"):
                context["type"] = comment[5:]
            elif comment.startswith("WIDTH:"):
                context["width"] = float(comment[6:])
            elif comment.startswith("HEIGHT:"):
                context["height"] = float(comment[7:])
            elif comment.startswith("NONPLANAR:"):
                words = comment[10:].split()
                if words[0] == "surface":
                    context["surface"], context["depth"] = int(words[1]), float(words[3])
                else:
                    context["surface"], context["depth"] = -1, 0.0
            words = code.split()
            if not words:
                continue
            command = words[0].upper()
            values = {w[0].upper(): (float(w[1:]) if len(w) > 1 else None) for w in words[1:]}
            if command == "G90":
                relative_xyz = relative_e = False
            elif command == "G91":
                relative_xyz = relative_e = True
            elif command == "M82":
                relative_e = False
            elif command == "M83":
                relative_e = True
            elif command == "G92":
                for i, axis in enumerate("XYZ"):
                    if values.get(axis) is not None:
                        pos[i] = values[axis]
                        resets.append((number, list(pos)))
                if values.get("E") is not None:
                    e_register = values["E"]
            elif command == "G28":
                named = [a for a in "XYZ" if a in values] or list("XYZ")
                for axis in named:
                    pos["XYZ".index(axis)] = 0.0
                resets.append((number, list(pos)))
            elif command in ("G0", "G1"):
                if values.get("F") is not None:
                    feed = values["F"] / 60.0
                if not any(a in values for a in "XYZE"):
                    continue
                start = list(pos)
                for i, axis in enumerate("XYZ"):
                    if values.get(axis) is not None:
                        pos[i] = pos[i] + values[axis] if relative_xyz else values[axis]
                filament = 0.0
                if values.get("E") is not None:
                    filament = values["E"] if relative_e else values["E"] - e_register
                    e_register = e_register + values["E"] if relative_e else values["E"]
                moved = any(abs(a - b) > 0 for a, b in zip(start, pos))
                moves.append(dict(line=number, start=start, end=list(pos), filament=filament, feed=feed,
                                  moved=moved, **context))
    return moves, resets


def expected_kind(move):
    if move["moved"]:
        return ToolpathSegment.EXTRUDE if move["filament"] > 0 else ToolpathSegment.TRAVEL
    return ToolpathSegment.RETRACT if move["filament"] < 0 else ToolpathSegment.UNRETRACT


class ToolpathTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/slice", timeout=60)
        cls.model = os.path.join(rospkg.RosPack().get_path(PKG), "models", "quarter_sphere.stl")
        cls.slice = rospy.ServiceProxy("/slice", Slice)
        cls.response = cls.slice(SliceRequest(mesh_path=cls.model, options_yaml=OPTIONS, return_toolpath=True,
                                              gcode_path="toolpath.gcode"))
        assert cls.response.success, cls.response.message
        cls.moves, cls.resets = parse_gcode(cls.response.gcode_path)

    def test_every_gcode_move_is_one_segment_in_order(self):
        segments = [s for s in self.response.toolpath.segments if s.kind != ToolpathSegment.SET_POSITION]
        self.assertGreater(len(self.moves), 1000, "the job should have many moves")
        self.assertEqual([s.gcode_line for s in segments], [m["line"] for m in self.moves],
                         "one segment per G0/G1 line of the G-code, in the file's order")

    def test_segments_rebuild_the_gcode_moves(self):
        segments = [s for s in self.response.toolpath.segments if s.kind != ToolpathSegment.SET_POSITION]
        worst_position = worst_extrusion = 0.0
        for segment, move in zip(segments, self.moves):
            where = "G-code line %d" % move["line"]
            end = segment.end.position
            worst_position = max(worst_position, max(abs(end.x - move["end"][0] * 1e-3), abs(end.y - move["end"][1] * 1e-3),
                                                     abs(end.z - move["end"][2] * 1e-3)))
            self.assertLessEqual(worst_position, 1e-6, "%s: end %s, G-code says %s mm" % (where, end, move["end"]))
            expected = move["filament"] * 1e-3
            error = abs(segment.extrusion - expected)
            self.assertLessEqual(error, 1e-6 * abs(expected) + 1e-12,
                                 "%s: extrusion %.9g m, G-code says %.9g m" % (where, segment.extrusion, expected))
            if expected:
                worst_extrusion = max(worst_extrusion, error / abs(expected))
            self.assertAlmostEqual(segment.feed_rate, move["feed"] * 1e-3, delta=1e-9, msg=where)
            self.assertEqual(segment.kind, expected_kind(move), where)
            o = segment.end.orientation
            self.assertEqual((o.x, o.y, o.z, o.w), (0.0, 0.0, 0.0, 1.0), "%s: the tool axis stays vertical" % where)
            self.assertEqual(segment.layer, move["layer"], where)
            self.assertAlmostEqual(segment.width, move["width"] * 1e-3, delta=1e-12, msg=where)
            self.assertAlmostEqual(segment.layer_height, move["height"] * 1e-3, delta=1e-12, msg=where)
            if segment.kind == ToolpathSegment.EXTRUDE:
                self.assertEqual(segment.role, ROLES.get(move["type"], ToolpathSegment.ROLE_NONE), where)
                self.assertEqual(segment.surface_id, move["surface"], where)
                self.assertAlmostEqual(segment.surface_depth, move["depth"] * 1e-3, delta=1e-12, msg=where)
            else:
                self.assertEqual(segment.role, ToolpathSegment.ROLE_NONE, where)
                self.assertEqual(segment.surface_id, -1, where)
        rospy.loginfo("toolpath: %d segments; worst position error %.3g m, worst extrusion error %.3g relative",
                      len(segments), worst_position, worst_extrusion)

    def test_segments_chain_from_the_start(self):
        toolpath = self.response.toolpath
        first = self.moves[0]["start"]
        self.assertAlmostEqual(toolpath.start.x, first[0] * 1e-3, delta=1e-9)
        self.assertAlmostEqual(toolpath.start.y, first[1] * 1e-3, delta=1e-9)
        self.assertAlmostEqual(toolpath.start.z, first[2] * 1e-3, delta=1e-9)
        at = (toolpath.start.x, toolpath.start.y, toolpath.start.z)
        moves = iter(self.moves)
        for segment in toolpath.segments:
            end = (segment.end.position.x, segment.end.position.y, segment.end.position.z)
            if segment.kind != ToolpathSegment.SET_POSITION:
                move = next(moves)
                self.assertLess(max(abs(a - b * 1e-3) for a, b in zip(at, move["start"])), 1e-6,
                                "G-code line %d starts where the segment before ends" % move["line"])
            at = end

    def test_the_job_has_every_kind_of_move_and_its_nonplanar_shells_marked(self):
        kinds = {s.kind for s in self.response.toolpath.segments}
        for kind in (ToolpathSegment.EXTRUDE, ToolpathSegment.TRAVEL, ToolpathSegment.RETRACT,
                     ToolpathSegment.UNRETRACT):
            self.assertIn(kind, kinds)
        surfaces = {s.surface_id for s in self.response.toolpath.segments if s.surface_id >= 0}
        self.assertTrue(surfaces, "the quarter sphere's top prints nonplanar: some segments name a surface")
        nonplanar_z = [s.end.position.z for s in self.response.toolpath.segments if s.surface_id >= 0]
        # The Ultimaker 2's whole-head cone (8 degrees) keeps the cap up to 8 degrees: its shells
        # climb 0.4 mm and run 0.4 mm below it, so their ends span more than half a millimetre.
        self.assertGreater(max(nonplanar_z) - min(nonplanar_z), 0.0005, "nonplanar shells climb the sphere")

    def test_header_names_the_frame_the_job_and_the_filament(self):
        toolpath = self.response.toolpath
        self.assertEqual(toolpath.header.frame_id, "print_bed")
        self.assertEqual(toolpath.job_id, self.response.job_id)
        profile = os.path.join(rospkg.RosPack().get_path(PKG), "config", "printers", "ultimaker2.yaml")
        with open(profile) as f:
            diameter_mm = yaml.safe_load(f)["filament_diameter_mm"]
        self.assertAlmostEqual(toolpath.filament_diameter, diameter_mm * 1e-3, delta=1e-12)

    def test_ironing_keeps_its_role(self):
        """Ironing was ROLE_NONE before the role map followed the slicer's role list."""
        response = self.slice(SliceRequest(mesh_path=self.model, options_yaml=OPTIONS + "ironing: top\n",
                                           return_toolpath=True, gcode_path="ironed.gcode", skip_markers=True))
        self.assertTrue(response.success, response.message)
        moves, _ = parse_gcode(response.gcode_path)
        ironing_lines = {m["line"] for m in moves if m["type"] == "Ironing" and m["filament"] > 0}
        self.assertGreater(len(ironing_lines), 10, "the job should iron its top")
        for segment in response.toolpath.segments:
            if segment.gcode_line in ironing_lines and segment.kind == ToolpathSegment.EXTRUDE:
                self.assertEqual(segment.role, ToolpathSegment.ROLE_IRONING, "G-code line %d" % segment.gcode_line)

    def test_latched_topic_carries_the_last_job(self):
        response = self.slice(SliceRequest(mesh_path=self.model, options_yaml=OPTIONS, return_toolpath=True,
                                           gcode_path="latched.gcode", skip_markers=True))
        self.assertTrue(response.success, response.message)
        # Subscribed after the job: only a latched topic still delivers it.
        latched = rospy.wait_for_message("/slicer_node/toolpath", Toolpath, timeout=30)
        self.assertEqual(latched.job_id, response.job_id)
        self.assertEqual([s.gcode_line for s in latched.segments], [s.gcode_line for s in response.toolpath.segments])
        self.assertEqual(latched.segments[-1].end, response.toolpath.segments[-1].end)

    def test_no_toolpath_unless_asked(self):
        response = self.slice(SliceRequest(mesh_path=self.model, options_yaml=OPTIONS, gcode_path="plain.gcode",
                                           skip_markers=True))
        self.assertTrue(response.success, response.message)
        self.assertEqual(len(response.toolpath.segments), 0, "return_toolpath is false: no toolpath in the reply")

    def test_action_returns_the_same_toolpath(self):
        client = actionlib.SimpleActionClient("/slice_action", SliceAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30)))
        client.send_goal(SliceGoal(mesh_path=self.model, options_yaml=OPTIONS, return_toolpath=True,
                                   gcode_path="toolpath_action.gcode"))
        self.assertTrue(client.wait_for_result(rospy.Duration(240)))
        result = client.get_result()
        self.assertTrue(result.success, result.message)
        lines = [s.gcode_line for s in result.toolpath.segments]
        self.assertEqual(lines, [s.gcode_line for s in self.response.toolpath.segments])
        worst = max(abs(a.end.position.z - b.end.position.z)
                    for a, b in zip(result.toolpath.segments, self.response.toolpath.segments))
        self.assertLess(worst, 1e-9, "the same job gives the same toolpath")


if __name__ == "__main__":
    rospy.init_node("toolpath_test")
    rostest.rosrun(PKG, "toolpath", ToolpathTest)
