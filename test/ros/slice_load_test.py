#!/usr/bin/env python3
"""/slice under load: simultaneous requests of different models each get the G-code a request
alone gets, and a long run of requests does not grow the node's resident memory."""
import filecmp
import os
import shutil
import sys
import tempfile
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import roslib.packages
import rospy
import rostest
from nonplanar_slicer.srv import Slice, SliceRequest

PKG = "nonplanar_slicer"
sys.path.insert(0, os.path.join(roslib.packages.get_pkg_dir(PKG), "test", "corpus"))
import make_corpus  # noqa: E402  (the corpus generator's mesh writers)

# Eight parts that differ in size, shape and facet count, so a mix-up between jobs shows.
MODELS = {
    "cube10": lambda: make_corpus.binary_stl(make_corpus.box(10, 10, 10)),
    "cube20": lambda: make_corpus.binary_stl(make_corpus.box(20, 20, 20)),
    "slab": lambda: make_corpus.binary_stl(make_corpus.box(40, 30, 3)),
    "tower": lambda: make_corpus.binary_stl(make_corpus.box(8, 8, 30)),
    "two_boxes": make_corpus.overlapping_boxes,
    "wavy20": lambda: make_corpus.wavy_part(n=20, size=30.0),
    "wavy30": lambda: make_corpus.wavy_part(n=30, size=25.0),
    "ascii_box": lambda: make_corpus.ascii_stl(make_corpus.box(15, 25, 12)),
}


def report(line):
    """Prints a figure where rostest --text shows it (the unittest runner captures stdout)."""
    sys.__stderr__.write(line + "\n")
    sys.__stderr__.flush()


def node_rss_kib(name="/slicer_node"):
    """VmRSS of the node's process, asked of the node itself through its XML-RPC getPid."""
    uri = rosgraph.Master("/slice_load_test").lookupNode(name)
    _, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/slice_load_test")
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS for pid %d" % pid)


class SliceLoadTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/slice", timeout=60)
        cls.tmp = tempfile.mkdtemp(prefix="nps_load_")
        cls.models = {}
        for name, make in MODELS.items():
            cls.models[name] = os.path.join(cls.tmp, name + ".stl")
            with open(cls.models[name], "wb") as f:
                f.write(make())
        cls.rounds = int(rospy.get_param("~rounds", 3))
        cls.sequential = int(rospy.get_param("~sequential", 100))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_1_simultaneous_requests_match_single_runs(self):
        proxy = rospy.ServiceProxy("/slice", Slice)
        alone, single_time = {}, 0.0
        for name, path in self.models.items():
            started = time.time()
            response = proxy(SliceRequest(mesh_path=path, gcode_path="alone_%s.gcode" % name))
            single_time += time.time() - started
            self.assertTrue(response.success, response.message)
            alone[name] = response
        round_times = []
        for r in range(self.rounds):
            replies = {}

            def ask(name, path):
                caller = rospy.ServiceProxy("/slice", Slice)  # a connection of its own per caller
                replies[name] = caller(SliceRequest(mesh_path=path, gcode_path="round%d_%s.gcode" % (r, name)))

            threads = [threading.Thread(target=ask, args=item) for item in self.models.items()]
            started = time.time()
            for t in threads:
                t.start()
            for t in threads:
                t.join(timeout=300)
            round_times.append(time.time() - started)
            self.assertEqual(set(replies), set(self.models))
            self.assertEqual(len({reply.job_id for reply in replies.values()}), len(replies))
            for name, reply in replies.items():
                self.assertTrue(reply.success, "%s in round %d: %s" % (name, r, reply.message))
                self.assertEqual(reply.layer_count, alone[name].layer_count, name)
                self.assertTrue(filecmp.cmp(reply.gcode_path, alone[name].gcode_path, shallow=False),
                                "%s in round %d differs from the same request alone" % (name, r))
                os.remove(reply.gcode_path)
        report("slice_load: 8 models one at a time: %.2f s; 8 at once, %d rounds: %s s"
              % (single_time, self.rounds, ", ".join("%.2f" % t for t in round_times)))

    def test_2_memory_stays_bounded_over_many_requests(self):
        proxy = rospy.ServiceProxy("/slice", Slice)
        models = list(self.models.values())
        # Warm-up: the allocator's pools, TBB's threads and the URDF caches settle first.
        for i in range(8):
            self.assertTrue(proxy(SliceRequest(mesh_path=models[i % len(models)], gcode_path="warm.gcode")).success)
        before = node_rss_kib()
        started = time.time()
        for i in range(self.sequential):
            response = proxy(SliceRequest(mesh_path=models[i % len(models)], gcode_path="seq.gcode"))
            self.assertTrue(response.success, response.message)
        elapsed = time.time() - started
        after = node_rss_kib()
        report("slice_load: %d requests in a row in %.1f s (%.0f ms each); node VmRSS %d -> %d KiB (%+d KiB)"
              % (self.sequential, elapsed, 1000.0 * elapsed / self.sequential, before, after, after - before))
        # One job's result (layers, toolpaths, markers, G-code text) is 1-5 MB for these parts; a
        # leak of any of it per request grows the node by 100 MB or more over 100 requests. The
        # allocator may keep a few freed arenas, so allow 32 MB.
        self.assertLess(after - before, 32 * 1024, "the node grew by %d KiB over %d requests" % (after - before, self.sequential))


if __name__ == "__main__":
    rospy.init_node("slice_load_test", anonymous=False)
    rostest.rosrun(PKG, "slice_load", SliceLoadTest)
