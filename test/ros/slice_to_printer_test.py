#!/usr/bin/env python3
"""/slice with stream_to_printer: the printer executes the sliced G-code exactly, once, in order."""
import os
import re
import shutil
import struct
import tempfile
import time
import unittest

import rospy
import rostest
from nonplanar_slicer.msg import PrinterStatus
from nonplanar_slicer.srv import Slice, SliceRequest

PKG = "nonplanar_slicer"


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


def gcode_commands(path):
    """The commands a Marlin host sends for the G-code file: comments and blanks dropped."""
    commands = []
    with open(path) as f:
        for line in f:
            command = re.sub(r"\([^)]*\)", "", line.split(";", 1)[0]).replace("\t", " ").strip()
            if command:
                commands.append(command)
    return commands


class SliceToPrinterTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="nps_stream_")
        self.statuses = []
        rospy.Subscriber("/printer/status", PrinterStatus, self.statuses.append)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_a_sliced_job_reaches_the_printer_exactly(self):
        rospy.wait_for_service("/slice", timeout=60)
        slice_ = rospy.ServiceProxy("/slice", Slice)
        model = os.path.join(self.tmp, "box.stl")
        write_box_stl(model, 20.0, 20.0, 4.0)
        response = slice_(SliceRequest(mesh_path=model, stream_to_printer=True))
        self.assertTrue(response.success, response.message)
        match = re.search(r"as job (\S+)", response.message)
        self.assertIsNotNone(match, "the reply should name the stream's job: " + response.message)
        job = match.group(1)
        # The printer prints one job at a time: a second stream is refused while this one runs.
        second = slice_(SliceRequest(mesh_path=model, stream_to_printer=True))
        self.assertFalse(second.success, "a second stream should wait: " + second.message)
        self.assertIn("busy", second.message)
        deadline = time.time() + 180
        state = None
        while time.time() < deadline:
            mine = [s for s in self.statuses if s.job_id == job]
            state = mine[-1].state if mine else None
            if state in ("done", "cancelled", "error", "halted"):
                break
            time.sleep(0.2)
        self.assertEqual(state, "done", "the driver's last status of %s: %s" % (job, state))
        expected = gcode_commands(response.gcode_path)
        with open(rospy.get_param("~log")) as f:
            # Without the driver's own lines: M110 numbering, M105 polls, the M115 query.
            executed = [l.rstrip("\n") for l in f if not re.match(r"(M110|M105|M115)( |$)", l)]
        self.assertEqual(len(executed), len(expected), "the printer executed %d commands of %d"
                         % (len(executed), len(expected)))
        self.assertEqual(executed, expected)
        # Done, the printer takes the next job.
        third = slice_(SliceRequest(mesh_path=model, stream_to_printer=True,
                                    options_yaml="layer_height_mm: 0.3"))
        self.assertTrue(third.success, third.message)


if __name__ == "__main__":
    rospy.init_node("slice_to_printer_test", anonymous=True)
    rostest.rosrun(PKG, "slice_to_printer", SliceToPrinterTest)
