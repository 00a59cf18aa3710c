#!/usr/bin/env python3
"""Streams G-code through printer_driver_node to nps_virtual_printer and checks what the printer did.

One file, three scenarios (the ~scenario parameter of the .test file picks one):
  clean    a sliced job prints exactly once, in order; bad chunks, bad lines and a missing port are
           reported on the status and the node keeps answering
  faults   the same job over a link with checksum errors, lost oks, busy periods and a disconnect
  control  pause, resume, cancel and emergency stop
The test starts the virtual printer itself (its options come from ~printer_args), so it owns the
printer's log; the driver finds the port when it appears, as it would find a printer switched on.
"""
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import roslib.packages
import rospkg
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nonplanar_slicer.msg import GcodeChunk, PrinterStatus
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

PKG = "nonplanar_slicer"


def program(name):
    """Returns the path of the package's executable 'name'."""
    found = roslib.packages.find_node(PKG, name)
    if not found:
        raise RuntimeError("no executable %s in package %s: build it first" % (name, PKG))
    return found[0]


def strip_comment(line):
    """The command of a G-code line as a Marlin host sends it: comments and outer blanks removed."""
    line = line.split(";", 1)[0]
    line = re.sub(r"\([^)]*\)", "", line)
    return line.replace("\t", " ").strip()


def job_commands(lines):
    """The commands the printer must execute for 'lines', in order."""
    return [c for c in (strip_comment(line) for line in lines) if c]


def read_lines(path):
    with open(path, encoding="utf-8", errors="surrogateescape") as f:
        return f.read().split("\n")


def printer_commands(log_path):
    """What the printer executed, without the driver's own lines: M110 renumbering, M105 polls
    (which heal lost oks) and M115 (the capability query)."""
    if not os.path.exists(log_path):
        return []
    with open(log_path, encoding="utf-8", errors="replace") as f:
        return [line.rstrip("\n") for line in f if not re.match(r"(M110|M105|M115)( |$)", line)]


def numbered_line(n, command):
    """The bytes a Marlin host sends for 'command' as line 'n'."""
    text = "N%d %s" % (n, command)
    checksum = 0
    for byte in text.encode("ascii"):
        checksum ^= byte
    return "%s*%d\n" % (text, checksum)


def first_difference(expected, got):
    for i, (a, b) in enumerate(zip(expected, got)):
        if a != b:
            return "first difference at command %d: expected %r, the printer executed %r" % (i, a, b)
    return "expected %d commands, the printer executed %d" % (len(expected), len(got))


def wait_for(condition, timeout, what):
    """Waits until condition() is true; fails with 'what' after 'timeout' seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.02)
    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))


class VirtualPrinter:
    """nps_virtual_printer on a pseudo-terminal linked at 'port'."""

    def __init__(self, port, baud, log_path, stats_path, extra_args):
        args = [program("nps_virtual_printer"), "--link", port, "--baud", str(baud), "--log", log_path,
                "--stats", stats_path] + extra_args
        self.process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        ready = self.process.stdout.readline()
        if not ready.startswith("ready"):
            raise RuntimeError("nps_virtual_printer did not start: %r (%s)" % (ready, " ".join(args)))
        # Keep reading its output so it never blocks on a full pipe.
        threading.Thread(target=self.process.stdout.read, daemon=True).start()

    def stop(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()


class StatusWatcher:
    """Keeps the latest printer/status and every (job, state) it went through."""

    def __init__(self, namespace=""):
        self.lock = threading.Lock()
        self.last = None
        self.states = []
        self.messages = []
        self.heating = []  # (hotend, target) of statuses while the hotend was below its target
        rospy.Subscriber(namespace + "/printer/status", PrinterStatus, self.on_status, queue_size=1000)

    def on_status(self, status):
        with self.lock:
            self.last = status
            if not self.states or self.states[-1] != (status.job_id, status.state):
                self.states.append((status.job_id, status.state))
            if status.message and (not self.messages or self.messages[-1] != status.message):
                self.messages.append(status.message)
            if status.state == "printing" and status.hotend_target > 0 and \
                    status.hotend_temperature < status.hotend_target - 5:
                self.heating.append((status.hotend_temperature, status.hotend_target))

    def latest(self):
        with self.lock:
            return self.last

    def states_of(self, job_id):
        with self.lock:
            return [state for job, state in self.states if job == job_id]

    def wait(self, predicate, timeout, what):
        """Waits for a status for which predicate(status) is true; returns it."""
        def matching():
            status = self.latest()
            return status if status is not None and predicate(status) else None
        return wait_for(matching, timeout, what)

    def wait_message(self, words, timeout):
        """Waits for a status message containing every one of 'words'; returns it."""
        def found():
            with self.lock:
                return next((m for m in self.messages if all(w in m for w in words)), None)
        return wait_for(found, timeout, "a status message with %s" % words)


class DiagnosticsWatcher:
    """Keeps every /diagnostics status of the driver on 'port' (as key -> value dicts)."""

    def __init__(self, port):
        self.lock = threading.Lock()
        self.name = "printer_driver: " + port
        self.reports = []
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_array, queue_size=100)

    def on_array(self, array):
        for status in array.status:
            if status.name == self.name:
                with self.lock:
                    self.reports.append((status.level, {kv.key: kv.value for kv in status.values}))

    def since(self, start):
        with self.lock:
            return self.reports[start:]

    def count(self):
        with self.lock:
            return len(self.reports)

    def next_report(self, timeout):
        """The first report published from now on (they come once a second)."""
        start = self.count()
        wait_for(lambda: self.count() > start, timeout, "a /diagnostics report of %s" % self.name)
        return self.since(start)[0]


class PrinterTestCase(unittest.TestCase):
    """Starts the virtual printer and sets up the driver's topics and services."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="nps_printer_test_")
        cls.port = rospy.get_param("~port")
        cls.baud = int(rospy.get_param("~baud"))
        cls.log_path = os.path.join(cls.tmp, "printer.log")
        cls.stats_path = os.path.join(cls.tmp, "printer_stats.json")
        printer_args = shlex.split(rospy.get_param("~printer_args", ""))
        if rospy.get_param("~ok_mode", "plain") == "advanced":
            printer_args.append("--advanced-ok")
        cls.printer = VirtualPrinter(cls.port, cls.baud, cls.log_path, cls.stats_path, printer_args)
        cls.status = StatusWatcher()
        cls.diagnostics = DiagnosticsWatcher(cls.port)
        cls.chunk_pub = rospy.Publisher("/printer/gcode", GcodeChunk, queue_size=100)
        for name in ("pause", "resume", "cancel", "emergency_stop"):
            rospy.wait_for_service("/printer/" + name, timeout=30)
            setattr(cls, name, rospy.ServiceProxy("/printer/" + name, Trigger))
        # The driver opens the port within its ~reconnect_interval of the link appearing.
        cls.status.wait(lambda s: s.state != "connecting", 30, "the driver to open %s" % cls.port)

    @classmethod
    def tearDownClass(cls):
        cls.printer.stop()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def restart_printer(self):
        """Replaces the printer by a new one (new log and statistics) at the same port."""
        self.printer.stop()
        self.status.wait(lambda s: s.state == "connecting", 10, "the driver to lose the port")
        for path in (self.log_path, self.stats_path):
            if os.path.exists(path):
                os.remove(path)
        type(self).printer = VirtualPrinter(self.port, self.baud, self.log_path, self.stats_path,
                                            shlex.split(rospy.get_param("~printer_args", "")))
        self.status.wait(lambda s: s.state != "connecting", 10, "the driver to reopen the port")

    def write_job(self, name, lines):
        path = os.path.join(self.tmp, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        return path

    def sliced_job(self):
        """Slices models/quarter_sphere.stl for the Ultimaker 2 (about 44,000 lines); returns the path."""
        path = os.path.join(self.tmp, "quarter_sphere.gcode")
        if not os.path.exists(path):
            model = os.path.join(rospkg.RosPack().get_path(PKG), "models", "quarter_sphere.stl")
            subprocess.run([program("nps_slice"), model, "-o", path, "--profile", "ultimaker2", "-q"],
                           check=True, stdout=subprocess.DEVNULL)
        return path

    def start_stream(self, path, job_id):
        stream = subprocess.Popen([program("stream_gcode"), path, "--job-id", job_id],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # A test that fails half-way must not leave a streamer behind.
        self.addCleanup(lambda: stream.poll() is None and stream.kill())
        return stream

    def finish_stream(self, stream, timeout):
        try:
            out, err = stream.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            stream.kill()
            out, err = stream.communicate()
            self.fail("stream_gcode did not finish within %d s: %s %s" % (timeout, out, err))
        return stream.returncode, out + err

    def log_length(self):
        return len(printer_commands(self.log_path))

    def assert_printed_exactly(self, lines, log_start):
        """The printer's log from command 'log_start' on is the commands of 'lines', nothing else."""
        expected = job_commands(lines)
        got = printer_commands(self.log_path)[log_start:]
        self.assertTrue(expected == got, first_difference(expected, got))

    def call(self, service):
        response = service()
        self.assertTrue(response.success, "%s refused: %s" % (service.resolved_name, response.message))
        return response


class CleanStreamTest(PrinterTestCase):
    def test_1_sliced_job_prints_every_command_once_in_order(self):
        path = self.sliced_job()
        lines = read_lines(path)
        self.assertGreater(len(lines), 20000)
        joints = []
        rospy.Subscriber("/printer/joint_states", JointState, joints.append, queue_size=10)
        start = self.log_length()
        reports_start = self.diagnostics.count()
        rc, output = self.finish_stream(self.start_stream(path, "sliced"), 120)
        self.assertEqual(rc, 0, output)
        self.assert_printed_exactly(lines, start)
        status = self.status.wait(lambda s: s.job_id == "sliced" and s.state == "done", 5, "the job done")
        self.assertEqual(status.lines_acknowledged, len(lines) - 1 if lines[-1] == "" else len(lines))
        self.assertEqual(status.layer, sum(1 for line in lines if line.strip() == ";LAYER_CHANGE") - 1)
        # The job ends with a 0.5 mm lift in relative mode and G28 X0 Y0: the head is parked over the
        # last layer, and the joints (metres, the URDF's) say so.
        last_z = [float(m.group(1)) for m in (re.search(r"^G1 .*Z([-0-9.]+)", line) for line in lines) if m][-2]
        wait_for(lambda: joints, 5, "/printer/joint_states")
        time.sleep(0.3)
        final = joints[-1]
        self.assertEqual(list(final.name), ["x", "y", "z"])
        self.assertAlmostEqual(final.position[0], 0.0, places=6)
        self.assertAlmostEqual(final.position[1], 0.0, places=6)
        self.assertAlmostEqual(final.position[2], (last_z + 0.5) / 1000.0, places=6)
        # /diagnostics: a healthy link, the firmware's greeting, a line rate while printing.
        level, values = self.diagnostics.next_report(5)
        self.assertEqual(level, DiagnosticStatus.OK, values)
        self.assertEqual(values["port open"], "true")
        self.assertIn("Marlin", values["firmware"])
        self.assertEqual(int(values["lines acknowledged"]), status.lines_acknowledged)
        for key in ("resend requests", "lines resent", "reply timeouts", "lost oks"):
            self.assertEqual(values[key], "0", "a clean link has no %s: %s" % (key, values))
        # One ok per command sent (comment and blank lines are not sent), and M110 N0's.
        self.assertGreater(int(values["oks"]), len(job_commands(lines)), values)
        self.assertEqual(int(values["lines written"]), int(values["oks"]), values)
        rates = [float(v["lines/s"]) for _, v in self.diagnostics.since(reports_start)]
        self.assertGreater(max(rates), 100.0, "lines/s while printing at 2,000,000 baud: %s" % rates)
        self.assertGreater(float(values["hotend target (C)"]), 0.0, "the job heats the nozzle: %s" % values)

    def test_2_chunks_of_another_job_or_beyond_the_room_are_refused(self):
        # A dwell keeps the job printing while the bad chunks arrive.
        lines = ["G4 S3"] + ["G1 X%d Y%d F6000" % (i % 200, i % 150) for i in range(3000)]
        path = self.write_job("dwell.gcode", lines)
        start = self.log_length()
        stream = self.start_stream(path, "dwell")
        status = self.status.wait(lambda s: s.job_id == "dwell" and s.state == "printing", 10, "job 'dwell' printing")
        self.chunk_pub.publish(GcodeChunk(job_id="intruder", seq=0, first_line=0, lines=["G1 X1"], total_lines=1,
                                          last=True))
        message = self.status.wait_message(["'intruder'", "refused", "'dwell'"], 5)
        self.assertIn("printing job 'dwell'", message)
        beyond = status.next_seq + status.room + 3
        self.chunk_pub.publish(GcodeChunk(job_id="dwell", seq=beyond, first_line=0, lines=["G1 X2"], total_lines=0))
        message = self.status.wait_message(["chunk %d of job 'dwell'" % beyond, "out of the window"], 5)
        self.assertIn("room", message)
        # The node still answers, and the job goes on untouched.
        self.call(self.pause)
        self.status.wait(lambda s: s.state == "paused", 5, "paused")
        self.call(self.resume)
        rc, output = self.finish_stream(stream, 60)
        self.assertEqual(rc, 0, output)
        self.assert_printed_exactly(lines, start)

    def check_refused_line(self, job_id, bad_line, words):
        lines = ["G1 X1 F6000", bad_line, "G1 X2"]
        start = self.log_length()
        stream = self.start_stream(self.write_job(job_id + ".gcode", lines), job_id)
        self.addCleanup(self.cancel)  # a failed check must not leave the driver busy for the next test
        status = self.status.wait(lambda s: s.job_id == job_id and s.state == "paused", 10,
                                  "job '%s' paused at its bad line" % job_id)
        for word in words + ["job line 2"]:
            self.assertIn(word, status.message)
        # The line before the bad one was printed, nothing after it: paused, not silently skipped.
        time.sleep(0.3)
        self.assertEqual(printer_commands(self.log_path)[start:], ["G1 X1 F6000"])
        self.call(self.cancel)
        rc, output = self.finish_stream(stream, 10)
        self.assertEqual(rc, 1, output)
        self.assertIn("cancelled", output)

    def test_3_a_line_longer_than_marlin_takes_pauses_the_job_with_a_message(self):
        self.check_refused_line("long_line", "M117 " + "A" * 100, ["96"])

    def test_4_a_non_ascii_line_pauses_the_job_with_a_message(self):
        self.check_refused_line("non_ascii", "M117 Grüße", ["ASCII"])

    def test_5_a_missing_port_is_reported_and_the_node_still_answers(self):
        missing = StatusWatcher("/missing")
        status = missing.wait(lambda s: True, 10, "/missing/printer/status")
        self.assertEqual(status.state, "connecting")
        self.assertIn(rospy.get_param("/missing/printer_driver/port"), status.message)
        level, values = DiagnosticsWatcher(rospy.get_param("/missing/printer_driver/port")).next_report(5)
        self.assertEqual(level, DiagnosticStatus.WARN, values)
        self.assertEqual(values["port open"], "false")
        rospy.wait_for_service("/missing/printer/pause", timeout=10)
        response = rospy.ServiceProxy("/missing/printer/pause", Trigger)()
        self.assertFalse(response.success)
        self.assertIn("connecting", response.message)


class FaultyLinkTest(PrinterTestCase):
    def test_sliced_job_prints_exactly_once_through_faults_and_a_disconnect(self):
        path = self.sliced_job()
        lines = read_lines(path)
        start = self.log_length()
        began = time.monotonic()
        rc, output = self.finish_stream(self.start_stream(path, "faulty"), 360)
        self.assertEqual(rc, 0, output)
        rospy.loginfo("printer_faults (%s oks, %d lines in flight): %d lines in %.1f s",
                      rospy.get_param("~ok_mode", "plain"), rospy.get_param("/printer_driver/lines_in_flight"),
                      len(lines), time.monotonic() - began)
        self.assert_printed_exactly(lines, start)
        self.assertTrue(self.status.heating, "the status never showed the hotend heating up")
        states = self.status.states_of("faulty")
        self.assertIn("connecting", states, "the disconnect should show on the status: %s" % states)
        after = states[states.index("connecting") + 1:]
        self.assertIn("printing", after, "printing should go on after the reconnect: %s" % states)
        self.assertEqual(states[-1], "done")
        # The faults did happen (the printer counts them at exit).
        self.printer.stop()
        with open(self.stats_path) as f:
            stats = f.read()
        injected = {}
        for kind in ("checksum_error", "lost_ok", "busy", "disconnect"):
            count = re.search(r'"%s": *(\d+)' % kind, stats)
            self.assertTrue(count and int(count.group(1)) > 0, "no %s fault injected: %s" % (kind, stats))
            injected[kind] = int(count.group(1))
        # The driver never sent more than the printer holds: no byte was lost to a full RX ring.
        self.assertIn('"rx_overflow_bytes": 0,', stats)
        # /diagnostics saw them: each garbled line asks for a resend; ADVANCED_OK's line numbers show
        # the lost oks (no more than the printer dropped: an ok lost beside a resend leaves no gap);
        # plain oks carry no number, so there they show as reply timeouts instead.
        _, values = self.diagnostics.next_report(5)
        rospy.loginfo("diagnostics after the faults: %s; injected: %s", values, injected)
        self.assertGreaterEqual(int(values["resend requests"]), injected["checksum_error"], values)
        if rospy.get_param("~ok_mode", "plain") == "advanced":
            self.assertGreater(int(values["lost oks"]), 0, values)
        self.assertLessEqual(int(values["lost oks"]), injected["lost_ok"], values)


class ControlTest(PrinterTestCase):
    def test_1_pause_resume_and_cancel_do_what_they_say(self):
        path = self.sliced_job()
        lines = read_lines(path)
        expected = job_commands(lines)
        start = self.log_length()
        stream = self.start_stream(path, "controlled")
        self.status.wait(lambda s: s.job_id == "controlled" and s.lines_acknowledged > 1000, 60, "1000 lines printed")
        self.call(self.pause)
        paused = self.status.wait(lambda s: s.state == "paused", 5, "paused")
        time.sleep(0.5)  # lines already in flight finish
        executed = self.log_length()
        time.sleep(1.0)
        self.assertEqual(self.log_length(), executed, "the printer executed lines while paused")
        self.call(self.resume)
        self.status.wait(lambda s: s.lines_acknowledged > paused.lines_acknowledged + 1000, 60, "printing on")
        self.call(self.cancel)
        self.status.wait(lambda s: s.state == "cancelled", 5, "cancelled")
        rc, output = self.finish_stream(stream, 10)
        self.assertEqual(rc, 1, output)
        self.assertIn("cancelled", output)
        time.sleep(0.5)
        got = printer_commands(self.log_path)[start:]
        time.sleep(0.5)
        self.assertEqual(len(printer_commands(self.log_path)[start:]), len(got), "lines executed after the cancel")
        self.assertLess(len(got), len(expected))
        self.assertTrue(got == expected[:len(got)], first_difference(expected[:len(got)], got))
        # A cancelled job is over: a new one is taken and printed.
        after = ["G1 X%d Y5 F6000" % i for i in range(50)]
        start = self.log_length()
        rc, output = self.finish_stream(self.start_stream(self.write_job("after.gcode", after), "after_cancel"), 30)
        self.assertEqual(rc, 0, output)
        self.assert_printed_exactly(after, start)

    def test_2_emergency_stop_overtakes_the_queued_lines(self):
        before = ["G1 X%d Y10 F6000" % i for i in range(40)]
        after = ["G1 X%d Y20 F6000" % i for i in range(200)]
        lines = before + ["G4 S5"] + after
        # A printer of its own, so that its byte count at exit is this job's alone.
        self.restart_printer()
        start = self.log_length()
        stream = self.start_stream(self.write_job("estop.gcode", lines), "estop")
        wait_for(lambda: before[-1] in printer_commands(self.log_path)[start:], 10, "the printer to reach the dwell")
        time.sleep(0.3)  # the printer dwells; the lines after G4 wait in its input
        self.call(self.emergency_stop)
        self.status.wait(lambda s: s.state == "halted", 5, "halted")
        wait_for(lambda: printer_commands(self.log_path)[-1:] == ["M112"], 5, "M112 in the printer's log")
        got = printer_commands(self.log_path)[start:]
        executed = got[:-1]
        # Everything up to the dwell ran, nothing queued behind it, then M112.
        self.assertIn(len(executed), (len(before), len(before) + 1), "executed: %s" % executed[-3:])
        self.assertEqual(executed, job_commands(lines)[:len(executed)])
        rc, output = self.finish_stream(stream, 10)
        self.assertEqual(rc, 1, output)
        self.assertIn("halted", output)
        # The printer had received more than it executed: numbered lines behind the dwell were in its
        # input when M112 overtook them.
        self.printer.stop()
        with open(self.stats_path) as f:
            received = int(re.search(r'"bytes_received": *(\d+)', f.read()).group(1))
        executed_bytes = len("M110 N0\n") + sum(len(numbered_line(i + 1, c)) for i, c in enumerate(executed))
        self.assertGreater(received, executed_bytes + len("M112\n") + len(numbered_line(99, after[0])),
                           "no line was queued behind the dwell, so the test shows nothing")


SCENARIOS = {"clean": CleanStreamTest, "faults": FaultyLinkTest, "control": ControlTest}

if __name__ == "__main__":
    rospy.init_node("printer_stream_test")
    scenario = rospy.get_param("~scenario")
    rostest.rosrun(PKG, "printer_" + scenario, SCENARIOS[scenario], sys.argv)
