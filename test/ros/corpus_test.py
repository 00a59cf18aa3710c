#!/usr/bin/env python3
"""Sends every case of test/corpus/manifest.yaml to /slice: each gets the answer the manifest
names, leaves no G-code behind when refused, and a good request right after it still slices."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import roslib.packages
import rospy
import rostest
import yaml
from nonplanar_slicer.srv import Slice, SliceRequest

PKG = "nonplanar_slicer"
SOURCE = roslib.packages.get_pkg_dir(PKG)


def options_yaml(case):
    if "yaml" in case:
        return case["yaml"]
    return "".join("%s: %s\n" % (key, value) for key, value in case.get("set", {}).items())


class CorpusTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/slice", timeout=60)
        cls.slice = rospy.ServiceProxy("/slice", Slice)
        cls.output_dir = os.path.realpath(rospy.get_param("/slicer_node/output_dir"))
        os.makedirs(cls.output_dir, exist_ok=True)
        cls.tmp = tempfile.mkdtemp(prefix="nps_corpus_")
        cls.corpus = os.path.join(cls.tmp, "corpus")
        cls.outside = os.path.join(cls.tmp, "outside")
        os.makedirs(cls.outside)
        subprocess.check_call([sys.executable, os.path.join(SOURCE, "test", "corpus", "make_corpus.py"), cls.corpus])
        cls.escape_link = os.path.join(cls.output_dir, "escape_link")
        if os.path.lexists(cls.escape_link):
            os.remove(cls.escape_link)
        os.symlink(cls.outside, cls.escape_link)
        with open(os.path.join(SOURCE, "test", "corpus", "manifest.yaml")) as f:
            cls.cases = [c for c in yaml.safe_load(f) if c.get("only") != "cli"]

    @classmethod
    def tearDownClass(cls):
        os.remove(cls.escape_link)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def request(self, case):
        request = SliceRequest(options_yaml=options_yaml(case), skip_markers=True)
        request.mesh_path = case.get("mesh_path", os.path.join(self.corpus, case.get("mesh", "cube20.stl")))
        profile = case.get("profile", "")
        if profile and "/" not in profile and os.path.exists(os.path.join(self.corpus, profile)):
            profile = os.path.join(self.corpus, profile)
        request.profile = profile
        request.gcode_path = case.get("gcode_path", "corpus_%s.gcode" % case["name"]).format(
            outside=self.outside, escape_link="escape_link")
        request.stream_to_printer = bool(case.get("stream_to_printer", False))
        return request

    def files_written(self):
        found = set()
        for folder in (self.output_dir, self.outside):
            for root, _, files in os.walk(folder):
                found |= {os.path.join(root, name) for name in files}
        return found

    def test_every_case_is_answered_and_the_node_keeps_serving(self):
        self.assertGreaterEqual(len(self.cases), 50)
        for case in self.cases:
            if case.get("skip_as_root") and os.geteuid() == 0:
                continue
            with self.subTest(case=case["name"]):
                before = self.files_written()
                response = self.slice(self.request(case))
                for word in case.get("words", []):
                    self.assertIn(word, response.message, "%s: %s" % (case["name"], case["why"]))
                self.assertNotIn("internal error", response.message)
                if case["expect"] == "error":
                    self.assertFalse(response.success, "%s should be refused: %s" % (case["name"], response.message))
                    self.assertEqual(self.files_written(), before, "a refused request must write nothing")
                else:
                    self.assertTrue(response.success, "%s: %s" % (case["name"], response.message))
                    self.assertTrue(os.path.isfile(response.gcode_path))
                after = self.slice(SliceRequest(mesh_path=os.path.join(self.corpus, "cube20.stl"),
                                                gcode_path="good_after.gcode", skip_markers=True))
                self.assertTrue(after.success, "after %s the node no longer slices: %s" % (case["name"], after.message))
        self.assertFalse(os.path.exists("/etc/corpus_x.gcode"))
        self.assertEqual(os.listdir(self.outside), [], "nothing may land outside ~output_dir")


if __name__ == "__main__":
    rospy.init_node("corpus_test", anonymous=True)
    rostest.rosrun(PKG, "corpus", CorpusTest)
