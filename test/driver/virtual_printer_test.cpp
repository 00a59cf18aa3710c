// Tests of nps_virtual_printer through its pseudo-terminal: numbering, checksums, faults, emergency stop, disconnect, pacing, exit.
#include "virtual_printer_process.hpp"

namespace nps {
namespace {

TEST_F(VirtualPrinter, ExecutesCorrectLinesAndLogsThemWithoutNumberOrChecksum) {
  printer = std::make_unique<VirtualPrinterProcess>();
  ASSERT_EQ(printer->ready_line(), "ready " + printer->link);
  port = std::make_unique<PrinterPort>(printer->link);
  port->send("M110 N0\n");
  const auto first = port->read_until_ok();
  ASSERT_GE(first.size(), 3u) << joined(first);
  EXPECT_EQ(first[0], "start") << "the printer greets the first host";
  EXPECT_EQ(first.back(), "ok");

  EXPECT_EQ(send_line(1, "G28").back(), "ok");
  EXPECT_EQ(send_line(2, "G1 X10 Y20 Z0.3 F3000").back(), "ok");
  const auto position = send_line(3, "M114");
  ASSERT_EQ(position.size(), 2u) << joined(position);
  EXPECT_TRUE(starts_with(position[0], "X:10.00 Y:20.00 Z:0.30")) << position[0];
  port->send("G1 X5\n");  // unnumbered lines are executed too
  EXPECT_EQ(port->read_until_ok().back(), "ok");

  const std::vector<std::string> expected = {"M110 N0", "G28", "G1 X10 Y20 Z0.3 F3000", "M114", "G1 X5"};
  EXPECT_EQ(printer->wait_for_log_lines(expected.size()), expected);
}

TEST_F(VirtualPrinter, RefusesAWrongChecksumWithResendAndDoesNotExecuteTheLine) {
  start();
  EXPECT_EQ(send_line(1, "G1 X1").back(), "ok");
  std::string garbled = numbered(2, "G1 X2");
  garbled[garbled.find('X')] = 'Y';  // one byte changed on the wire
  port->send(garbled);
  const auto replies = port->read_until_ok();
  const std::vector<std::string> expected = {"Error:checksum mismatch, Last Line: 1", "Resend: 2", "ok"};
  EXPECT_EQ(replies, expected);
  EXPECT_EQ(send_line(2, "G1 X2").back(), "ok") << "the resent line is accepted";
  const std::vector<std::string> log = {"M110 N0", "G1 X1", "G1 X2"};
  EXPECT_EQ(printer->wait_for_log_lines(log.size()), log);
}

TEST_F(VirtualPrinter, RefusesDuplicateAndSkippedLineNumbersWithoutExecutingThem) {
  start();
  EXPECT_EQ(send_line(1, "G1 X1").back(), "ok");
  EXPECT_EQ(send_line(2, "G1 X2").back(), "ok");
  const std::vector<std::string> refused = {"Error:Line Number is not Last Line Number+1, Last Line: 2", "Resend: 3",
                                            "ok"};
  EXPECT_EQ(send_line(2, "G1 X2"), refused) << "a duplicate";
  EXPECT_EQ(send_line(4, "G1 X4"), refused) << "a skipped number";
  EXPECT_EQ(send_line(3, "G1 X3").back(), "ok");
  EXPECT_EQ(send_line(4, "G1 X4").back(), "ok");
  const std::vector<std::string> log = {"M110 N0", "G1 X1", "G1 X2", "G1 X3", "G1 X4"};
  EXPECT_EQ(printer->wait_for_log_lines(log.size()), log);
  EXPECT_EQ(printer->terminate(), 0);
  const std::string stats = read_text(printer->stats);
  EXPECT_NE(stats.find("\"duplicates_refused\": 1,"), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"out_of_order_refused\": 1,"), std::string::npos) << stats;
}

TEST_F(VirtualPrinter, StartsAsARoslaunchNodeWhoseRemappingArgumentsItLeavesAlone) {
  // roslaunch appends these to every node; the printer must start and work as usual.
  start({"__name:=virtual_printer", "__log:=/tmp/virtual_printer.log"});
  EXPECT_EQ(send_line(1, "G1 X1").back(), "ok");
  EXPECT_EQ(printer->wait_for_log_lines(2), (std::vector<std::string>{"M110 N0", "G1 X1"}));
}

TEST_F(VirtualPrinter, M110SetsTheNumbering) {
  start();
  EXPECT_EQ(send_line(1, "G1 X1").back(), "ok");
  EXPECT_EQ(send_line(2, "G1 X2").back(), "ok");
  port->send("M110 N0\n");  // a new job
  EXPECT_EQ(port->read_until_ok().back(), "ok");
  EXPECT_EQ(send_line(1, "G1 X3").back(), "ok") << "numbering starts again at 1";
  EXPECT_EQ(send_line(2, "M110 N100").back(), "ok") << "a numbered M110 is not checked against the numbering";
  EXPECT_EQ(send_line(101, "G1 X4").back(), "ok");
  const std::vector<std::string> log = {"M110 N0", "G1 X1", "G1 X2", "M110 N0", "G1 X3", "M110 N100", "G1 X4"};
  EXPECT_EQ(printer->wait_for_log_lines(log.size()), log);
}

TEST_F(VirtualPrinter, ChecksumErrorLinesHitExactlyTheListedLinesOnce) {
  start({"--checksum-error-lines", "2,4"});
  std::vector<unsigned> garbled;
  for (unsigned n = 1; n <= 5; ++n) {
    auto replies = send_line(n, "G1 X" + std::to_string(n));
    ASSERT_FALSE(replies.empty()) << "no answer to line " << n;
    if (replies.front() == "Error:checksum mismatch, Last Line: " + std::to_string(n - 1)) {
      garbled.push_back(n);
      EXPECT_EQ(replies.at(1), "Resend: " + std::to_string(n));
      replies = send_line(n, "G1 X" + std::to_string(n));
    }
    EXPECT_EQ(replies, std::vector<std::string>{"ok"}) << "line " << n;
  }
  EXPECT_EQ(garbled, (std::vector<unsigned>{2, 4}));
  const std::vector<std::string> log = {"M110 N0", "G1 X1", "G1 X2", "G1 X3", "G1 X4", "G1 X5"};
  EXPECT_EQ(printer->wait_for_log_lines(log.size()), log);
  EXPECT_EQ(printer->terminate(), 0);
  const std::string stats = read_text(printer->stats);
  EXPECT_NE(stats.find("\"checksum_error\": 2,"), std::string::npos) << stats;
}

TEST_F(VirtualPrinter, LostOkRateOneExecutesEveryLineButNeverAcknowledges) {
  start({"--lost-ok-rate", "1"});
  port->send(numbered(1, "G1 X1") + numbered(2, "G1 X2") + numbered(3, "M114"));
  const std::vector<std::string> log = {"M110 N0", "G1 X1", "G1 X2", "M114"};
  EXPECT_EQ(printer->wait_for_log_lines(log.size()), log);
  const auto replies = port->read_for(0.3);
  EXPECT_TRUE(std::none_of(replies.begin(), replies.end(), is_ok)) << joined(replies);
  EXPECT_EQ(replies.size(), 1u) << "only M114's position line:\n" << joined(replies);
}

TEST_F(VirtualPrinter, BusyPeriodsSendKeepAlivesBeforeTheOk) {
  start({"--busy-rate", "1", "--busy-seconds", "0.8", "--busy-interval", "0.2"});
  const auto replies = send_line(1, "G1 X1");
  ASSERT_FALSE(replies.empty());
  EXPECT_EQ(replies.back(), "ok");
  const auto keep_alives = std::count(replies.begin(), replies.end(), "echo:busy: processing");
  EXPECT_GE(keep_alives, 2) << joined(replies);
  EXPECT_EQ(printer->wait_for_log_lines(2).back(), "G1 X1");
}

TEST_F(VirtualPrinter, M109WaitsForTheHotendAndReportsTemperaturesMeanwhile) {
  start({"--heat-rate", "200"});
  const auto replies = send_line(1, "M109 S200");
  ASSERT_FALSE(replies.empty());
  EXPECT_EQ(replies.back(), "ok");
  std::vector<double> reported;
  for (const std::string& line : replies) {
    double t = 0, target = 0;
    if (std::sscanf(line.c_str(), "T:%lf /%lf", &t, &target) == 2) {
      EXPECT_EQ(target, 200.0) << line;
      reported.push_back(t);
    }
  }
  ASSERT_FALSE(reported.empty()) << "no temperature report while waiting:\n" << joined(replies);
  EXPECT_LT(reported.front(), 100.0) << "the wait starts cold";
  const auto now = send_line(2, "M105");
  double t = 0, target = 0;
  ASSERT_EQ(std::sscanf(now.back().c_str(), "ok T:%lf /%lf", &t, &target), 2) << now.back();
  EXPECT_NEAR(t, 200.0, 1.0) << "M109 returns once the hotend is at temperature";
}

TEST_F(VirtualPrinter, M155ReportsTemperaturesUnasked) {
  start();
  EXPECT_EQ(send_line(1, "M155 S0.2").back(), "ok");
  const auto replies = port->read_for(0.7);
  const auto reports =
      std::count_if(replies.begin(), replies.end(), [](const std::string& l) { return starts_with(l, "T:"); });
  EXPECT_GE(reports, 2) << joined(replies);
}

TEST_F(VirtualPrinter, AdvancedOkNamesTheLastLine) {
  start({"--advanced-ok"});
  const auto replies = send_line(1, "G1 X1");
  EXPECT_TRUE(starts_with(replies.back(), "ok N1 P")) << replies.back();
}

TEST_F(VirtualPrinter, EmergencyStopDuringADwellHaltsAtOnceAndDropsQueuedLines) {
  start();
  port->send(numbered(1, "G4 S30"));
  ASSERT_EQ(printer->wait_for_log_lines(2).back(), "G4 S30") << "the dwell started";
  // Queued behind the dwell, then the emergency stop.
  port->send(numbered(2, "G1 X5") + numbered(3, "G1 X6") + "M112\n");
  const auto replies = port->read_until([](const std::string& l) { return l == "Error:Printer halted. kill() called!"; });
  ASSERT_FALSE(replies.empty()) << "no halt within " << kPatienceS << " s, though the dwell is 30 s";
  EXPECT_EQ(replies.back(), "Error:Printer halted. kill() called!");
  EXPECT_TRUE(std::none_of(replies.begin(), replies.end(), is_ok)) << joined(replies);
  // A halted printer answers nothing but the error.
  port->send(numbered(4, "G1 X7"));
  const auto after = port->read_for(0.3);
  EXPECT_EQ(after, std::vector<std::string>{"Error:Printer halted. kill() called!"});
  const std::vector<std::string> log = {"M110 N0", "G4 S30", "M112"};
  EXPECT_EQ(printer->wait_for_log_lines(log.size()), log);
}

TEST_F(VirtualPrinter, DisconnectDropsThePortAndReconnectsAtTheSameLinkKeepingTheNumbering) {
  start({"--disconnect-at-line", "2", "--reconnect-after", "0.3"});
  EXPECT_EQ(send_line(1, "G1 X1").back(), "ok");
  port->send(numbered(2, "G1 X2"));
  const auto replies = port->read_until_ok();
  EXPECT_TRUE(port->disconnected()) << "the port should report EIO or hang-up:\n" << joined(replies);
  EXPECT_TRUE(std::none_of(replies.begin(), replies.end(), is_ok)) << joined(replies);

  // The link comes back to a new pty.
  std::unique_ptr<PrinterPort> again;
  for (const double deadline = now_s() + kPatienceS; now_s() < deadline;) {
    again = std::make_unique<PrinterPort>(printer->link);
    if (again->is_open()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(again && again->is_open()) << "no port at " << printer->link << " after the disconnect";
  port = std::move(again);
  // The host resends its unacknowledged line: it was executed, so it is a duplicate now.
  const std::vector<std::string> duplicate = {"Error:Line Number is not Last Line Number+1, Last Line: 2",
                                              "Resend: 3", "ok"};
  EXPECT_EQ(send_line(2, "G1 X2"), duplicate) << "no 'start' again, the numbering continues";
  EXPECT_EQ(send_line(3, "G1 X3"), std::vector<std::string>{"ok"});
  const std::vector<std::string> log = {"M110 N0", "G1 X1", "G1 X2", "G1 X3"};
  EXPECT_EQ(printer->wait_for_log_lines(log.size()), log);
}

TEST_F(VirtualPrinter, ReadsNoFasterThanTheBaudRateAllows) {
  start({"--baud", "9600", "--time-scale", "0"});  // 960 bytes per second; moves take no time
  std::string burst;
  for (unsigned n = 1; n <= 32; ++n) burst += numbered(n, "G1 X" + std::to_string(n) + ".125 Y20.250 E0.03125");
  const double sent_s = now_s();
  port->send(burst);  // all at once: only the printer's pacing spreads them out
  std::size_t oks = 0;
  port->read_until([&](const std::string& line) { return is_ok(line) && ++oks == 32; }, 10.0);
  const double elapsed_s = now_s() - sent_s;
  ASSERT_EQ(oks, 32u);
  const double bytes_per_s = burst.size() / elapsed_s;
  // Generous: 10 % above baud/10 plus the pacer's 16-byte burst over the whole transfer.
  EXPECT_LE(bytes_per_s, 960.0 * 1.1 + 16.0 / elapsed_s) << burst.size() << " bytes in " << elapsed_s << " s";
}

TEST_F(VirtualPrinter, SigtermRemovesTheLinkAndWritesStatistics) {
  start();
  EXPECT_EQ(send_line(1, "G1 X1").back(), "ok");
  EXPECT_EQ(send_line(1, "G1 X1").back(), "ok");  // refused as a duplicate
  EXPECT_EQ(printer->terminate(), 0);
  EXPECT_FALSE(std::filesystem::is_symlink(printer->link)) << "the link outlives the printer";
  const std::string stats = read_text(printer->stats);
  EXPECT_NE(stats.find("\"lines_executed\": 2,"), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"duplicates_refused\": 1,"), std::string::npos) << stats;
  const std::size_t sent = std::string("M110 N0\n").size() + 2 * numbered(1, "G1 X1").size();
  EXPECT_NE(stats.find("\"bytes_received\": " + std::to_string(sent) + ","), std::string::npos) << stats;
}

struct Refusal {
  std::string arguments;
  std::vector<std::string> words;  // the message must name these
};

TEST(VirtualPrinterOptions, BadOptionsAreRefusedNamingOptionValueAndWhatIsAllowed) {
  const std::vector<Refusal> cases = {
      {"--link /tmp/x --baud fast", {"--baud", "'fast'", "whole number"}},
      {"--link /tmp/x --lost-ok-rate 2", {"--lost-ok-rate", "'2'", "0 to 1"}},
      {"--link /tmp/x --checksum-error-lines 3,x", {"--checksum-error-lines", "'x'", "line numbers"}},
      {"--link /tmp/x --busy-interval 0", {"--busy-interval", "'0'", "above 0"}},
      {"--link /tmp/x --colour red", {"unknown option", "--colour"}},
      {"--link /tmp/x --seed", {"--seed", "needs a value"}},
      {"--baud 9600", {"--link", "required"}},
  };
  for (const Refusal& c : cases) {
    const std::string command = std::string(NPS_VIRTUAL_PRINTER) + " " + c.arguments + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    std::array<char, 4096> buffer;
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) output.append(buffer.data(), n);
    const int status = pclose(pipe);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << c.arguments << ":\n" << output;
    for (const std::string& word : c.words) {
      EXPECT_NE(output.find(word), std::string::npos) << c.arguments << ": missing '" << word << "' in:\n" << output;
    }
  }
}

}  // namespace
}  // namespace nps
