// Tests of MarlinHost with the printer's replies written by hand: what each Marlin answer means to the host.
#include "nonplanar_slicer/driver/marlin_host.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "nonplanar_slicer/driver/gcode_line.hpp"

namespace nps::driver {
namespace {

std::size_t count_kind(const std::vector<HostEvent>& events, HostEvent::Kind kind) {
  return static_cast<std::size_t>(std::count_if(
      events.begin(), events.end(), [kind](const HostEvent& event) { return event.kind == kind; }));
}

std::vector<std::string> lines_of(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The numbered lines of 'output' (the host's M105 polls left out).
std::vector<std::string> numbered_of(const std::string& output) {
  std::vector<std::string> lines;
  for (const std::string& line : lines_of(output)) {
    if (line != "M105") lines.push_back(line);
  }
  return lines;
}

std::vector<std::string> numbered(std::uint32_t first, const std::vector<std::string>& commands) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < commands.size(); ++i)
    lines.push_back(numbered_gcode_line(first + static_cast<std::uint32_t>(i), commands[i]));
  return lines;
}

void reply(MarlinHost& host, const std::vector<std::string>& lines, double now_s = 0) {
  for (const std::string& line : lines) host.on_printer_line(line, now_s);
}

MarlinHost host_after_handshake(const std::vector<std::string>& commands, MarlinHostOptions options = {},
                                const std::string& m110_ok = "ok") {
  MarlinHost host(options);
  host.start_job(0);
  for (std::size_t i = 0; i < commands.size(); ++i)
    host.enqueue(commands[i], static_cast<std::uint32_t>(i + 1));
  EXPECT_EQ(host.take_output(0), "M110 N0\n");
  EXPECT_EQ(host.take_output(0), "") << "numbered lines wait for the M110's ok";
  host.on_printer_line(m110_ok, 0);
  return host;
}

const std::vector<std::string> kSix = {"G1 X1", "G1 X2", "G1 X3", "G1 X4", "G1 X5", "G1 X6"};

TEST(MarlinHost, AResendTrainIsWaitedOutThenTheRefusedLinesGoOutOnce) {
  MarlinHost host = host_after_handshake(kSix);
  EXPECT_EQ(lines_of(host.take_output(0)), numbered(1, {"G1 X1", "G1 X2", "G1 X3", "G1 X4"}));
  host.on_printer_line("ok", 0);
  EXPECT_EQ(lines_of(host.take_output(0)), numbered(5, {"G1 X5"}));
  // Line 2 arrives garbled; 3, 4 and 5 were on the wire behind it: some are flushed with the RX
  // ring, the others arrive later and are refused too.
  reply(host, {"Error:checksum mismatch, Last Line: 1", "Resend: 2", "ok"});
  EXPECT_EQ(host.take_output(0.001), "") << "lines still on the wire would be refused again";
  reply(host, {"Error:Line Number is not Last Line Number+1, Last Line: 1", "rs 2", "ok"}, 0.002);
  EXPECT_EQ(host.take_output(0.003), "");
  EXPECT_EQ(lines_of(host.take_output(1.0)), numbered(2, {"G1 X2", "G1 X3", "G1 X4", "G1 X5"}))
      << "once the wire is quiet, from the refused line on, each once";
  EXPECT_EQ(host.acknowledged_job_lines(), 1u) << "the refusals' oks answer nothing that was executed";
  for (int line = 2; line <= 5; ++line) host.on_printer_line("ok", 1.0);
  EXPECT_EQ(host.acknowledged_job_lines(), 5u);
}

TEST(MarlinHost, OksOfLinesTakenBeforeTheRefusedOneStillCome) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3", "G1 X4"});
  host.take_output(0);
  // Lines 1 and 2 wait in the printer's queue while line 3 is refused.
  reply(host, {"Error:checksum mismatch, Last Line: 2", "Resend: 3", "ok"});
  EXPECT_EQ(host.acknowledged_job_lines(), 0u) << "taken is not executed";
  reply(host, {"ok", "ok"});
  EXPECT_EQ(host.acknowledged_job_lines(), 2u);
  EXPECT_EQ(lines_of(host.take_output(1)), numbered(3, {"G1 X3", "G1 X4"})) << "lines 1 and 2 are not sent again";
  reply(host, {"ok", "ok"}, 1);
  EXPECT_EQ(host.acknowledged_job_lines(), 4u);
  EXPECT_EQ(host.state(), HostState::Printing);
}

TEST(MarlinHost, AResentLineGarbledAgainIsResentAgain) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3"});
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 3u);
  reply(host, {"Error:checksum mismatch, Last Line: 0", "Resend: 1", "ok"});
  for (int stale = 2; stale <= 3; ++stale)
    reply(host, {"Error:Line Number is not Last Line Number+1, Last Line: 0", "Resend: 1", "ok"});
  EXPECT_EQ(lines_of(host.take_output(1)).size(), 3u) << "lines 1 to 3 again, once each";
  reply(host, {"Error:checksum mismatch, Last Line: 0", "Resend: 1", "ok"}, 1);
  const auto again = lines_of(host.take_output(2));
  ASSERT_FALSE(again.empty());
  EXPECT_EQ(again[0], numbered_gcode_line(1, "G1 X1"));
}

TEST(MarlinHost, AStartBeforeTheFirstLineIsHarmlessAndALostM110OkIsSentAgain) {
  MarlinHost host;
  host.start_job(0);
  host.enqueue("G1 X1", 1);
  EXPECT_EQ(host.take_output(0), "M110 N0\n");
  host.on_printer_line("start", 0.1);  // the printer greets the first bytes it sees
  host.on_printer_line("echo:Marlin 2.1", 0.1);
  EXPECT_EQ(host.state(), HostState::Printing);
  EXPECT_EQ(host.take_output(3), "");
  EXPECT_EQ(host.take_output(5.2), "M110 N0\n") << "its ok never came";
  host.on_printer_line("ok", 5.3);
  EXPECT_EQ(lines_of(host.take_output(5.3)), numbered(1, {"G1 X1"}));
  EXPECT_EQ(count_kind(host.take_events(), HostEvent::Kind::PrinterRestarted), 0u);
}

TEST(MarlinHost, AdvancedOkConfirmsEveryLineUpToItsNumber) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3", "G1 X4", "G1 X5"});
  host.take_output(0);
  host.on_printer_line("ok N3 P15 B3", 0);
  EXPECT_EQ(host.acknowledged_job_lines(), 3u);
  EXPECT_EQ(host.queued_lines(), 2u);
  EXPECT_EQ(numbered_of(host.take_output(0)), numbered(5, {"G1 X5"}));
  host.on_printer_line("ok N5 P15 B3", 0);
  EXPECT_EQ(host.acknowledged_job_lines(), 5u) << "the ok of line 4 was lost; line 5's covers it";
}

TEST(MarlinHost, NeverMoreUnreadBytesThanTheRxRingHolds) {
  const std::string text(50, 'a');  // "N1 M117 aaa...*cs\n": about 62 bytes
  MarlinHost host = host_after_handshake({"M117 " + text, "M117 " + text, "M117 " + text, "M117 " + text});
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 2u) << "a third line would not fit the 128-byte ring";
  host.on_printer_line("ok", 0);
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 1u);
}

TEST(MarlinHost, AdvancedOkFreeSlotsTellWhichLinesLeftTheRxRing) {
  const std::string text(50, 'a');
  const std::vector<std::string> four(4, "M117 " + text);
  // The M110's "B3" shows BUFSIZE 4; "ok N1 ... B2" then says line 2 is queued behind line 1.
  MarlinHost host = host_after_handshake(four, {}, "ok P15 B3");
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 2u);
  host.on_printer_line("ok N1 P15 B2", 0);
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 2u) << "line 2 is out of the ring: lines 3 and 4 fit";
}

TEST(MarlinHost, ALongCommandGetsTheLongTimeoutAndTheHostAsksWithM105) {
  MarlinHost host = host_after_handshake({"G1 X1", "G28", "G1 X3"});
  host.take_output(0);
  host.on_printer_line("ok", 0.1);
  EXPECT_TRUE(numbered_of(host.take_output(5.0)).empty()) << "G28 may take minutes without a word";
  host.on_printer_line("echo:busy: processing", 890);
  EXPECT_EQ(host.take_output(1000), "") << "busy restarts the timeout";
  EXPECT_EQ(lines_of(host.take_output(1791)), std::vector<std::string>{"M105"}) << "no line is sent again";
  EXPECT_EQ(count_kind(host.take_events(), HostEvent::Kind::Warning), 1u);
}

TEST(MarlinHost, ALostOkIsHealedByAnM105PollWithoutSendingTheLineAgain) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3"}, MarlinHostOptions{1});
  EXPECT_EQ(lines_of(host.take_output(0)), numbered(1, {"G1 X1"}));
  host.on_printer_line("ok", 0.5);
  EXPECT_EQ(lines_of(host.take_output(0.5)), numbered(2, {"G1 X2"}));
  // Line 2's ok is lost. Half a reply timeout after the last poll the host asks.
  EXPECT_EQ(host.take_output(2.0), "");
  EXPECT_EQ(lines_of(host.take_output(2.6)), std::vector<std::string>{"M105"});
  host.on_printer_line("ok T:20.0 /0.0 B:20.0 /0.0 @:0 B@:0", 2.7);
  EXPECT_EQ(host.acknowledged_job_lines(), 2u) << "every line before the M105 is executed";
  EXPECT_EQ(lines_of(host.take_output(2.7)), numbered(3, {"G1 X3"}));
}

TEST(MarlinHost, AResendRequestMakesAnOutstandingPollProveOnlyWhatWasTaken) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3"}, MarlinHostOptions{2});
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 2u);
  EXPECT_EQ(lines_of(host.take_output(2.6)), std::vector<std::string>{"M105"});
  // Line 2 is refused after the poll was written: the poll may have been flushed with it, and if
  // its answer comes it does not prove line 2.
  reply(host, {"Error:checksum mismatch, Last Line: 1", "Resend: 2", "ok"}, 2.6);
  host.on_printer_line("ok", 2.6);  // line 1
  host.on_printer_line("ok T:20.0 /0.0 B:20.0 /0.0 @:0 B@:0", 2.6);
  EXPECT_EQ(host.acknowledged_job_lines(), 1u);
  EXPECT_EQ(numbered_of(host.take_output(3)), numbered(2, {"G1 X2", "G1 X3"}));
}

TEST(MarlinHost, PauseSendsNothingNewResumeGoesOnCancelDropsTheQueue) {
  MarlinHost host = host_after_handshake(kSix);
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 4u);
  host.pause();
  EXPECT_EQ(host.state(), HostState::Paused);
  host.on_printer_line("ok", 0);
  host.on_printer_line("ok", 0);
  EXPECT_EQ(host.acknowledged_job_lines(), 2u) << "lines already sent still complete";
  EXPECT_EQ(host.take_output(100), "") << "paused: nothing new, not even after a long silence";
  host.resume();
  EXPECT_EQ(lines_of(host.take_output(100)), (std::vector<std::string>{"M105", numbered_gcode_line(5, "G1 X5")}))
      << "a poll is due after the pause; with it, four lines fill the printer's queue";
  host.on_printer_line("ok", 100);
  EXPECT_EQ(numbered_of(host.take_output(100)), numbered(6, {"G1 X6"}));
  host.cancel();
  EXPECT_EQ(host.state(), HostState::Cancelled);
  EXPECT_EQ(host.queued_lines(), 0u);
  EXPECT_EQ(host.take_output(200), "");
  EXPECT_NE(host.enqueue("G1 X7", 7), "") << "a cancelled job takes no lines";
}

TEST(MarlinHost, RefusesATooLongAndANonAsciiLineNamingTheJobLine) {
  MarlinHost host;
  host.start_job(0);
  EXPECT_EQ(host.enqueue("G1 X1", 1), "");
  const std::string too_long = host.enqueue("M117 " + std::string(100, 'x'), 2);
  EXPECT_EQ(too_long.rfind("job line 2: line is ", 0), 0u) << too_long;
  EXPECT_NE(too_long.find("at most 96"), std::string::npos) << too_long;
  EXPECT_EQ(host.state(), HostState::Paused) << "the print cannot silently go on without the line";
  const std::string non_ascii = host.enqueue("M117 caf\xC3\xA9", 3);
  EXPECT_EQ(non_ascii.rfind("job line 3: byte 0xC3 at column 9", 0), 0u) << non_ascii;
  const auto events = host.take_events();
  ASSERT_EQ(count_kind(events, HostEvent::Kind::Error), 2u);
  EXPECT_EQ(events[0].text, too_long);
  EXPECT_EQ(host.take_output(1), "") << "paused: nothing is sent";
  EXPECT_NE(host.enqueue("M110 N5", 4), "") << "renumbering would break the host's count";
}

TEST(MarlinHost, TemperaturesAreKeptAcrossReportsWithoutTargets) {
  MarlinHost host;
  host.on_printer_line("T:150.2 /210.0 B:59.0 /60.0 @:64 B@:0", 0);
  host.on_printer_line(" T:180.5 E:0 W:?", 1);
  EXPECT_DOUBLE_EQ(host.temperatures().hotend, 180.5);
  EXPECT_DOUBLE_EQ(host.temperatures().hotend_target, 210.0);
  EXPECT_DOUBLE_EQ(host.temperatures().bed, 59.0);
  EXPECT_EQ(count_kind(host.take_events(), HostEvent::Kind::Temperatures), 2u);
}

TEST(MarlinHost, StateNamesMatchThePrinterStatusMessage) {
  EXPECT_STREQ(to_string(HostState::Idle), "idle");
  EXPECT_STREQ(to_string(HostState::Printing), "printing");
  EXPECT_STREQ(to_string(HostState::Disconnected), "connecting");
  EXPECT_STREQ(to_string(HostState::Halted), "halted");
  EXPECT_STREQ(to_string(HostState::Cancelled), "cancelled");
}

}  // namespace
}  // namespace nps::driver
