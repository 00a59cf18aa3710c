// Tests of nps_virtual_printer's Marlin buffering through its pseudo-terminal: the RX ring, the queue, oks when executed.
#include "virtual_printer_process.hpp"

namespace nps {
namespace {

// Its own fixture type: gtest wants one fixture class per test suite name.
class VirtualPrinterBuffering : public VirtualPrinter {};

TEST_F(VirtualPrinterBuffering, ARefusedLineIsAnsweredAtOnceWhileEarlierLinesWaitAndLinesBehindItGetNoAnswer) {
  start({"--time-scale", "0"});
  port->send(numbered(1, "G4 P400"));
  ASSERT_EQ(printer->wait_for_log_lines(2).back(), "G4 P400") << "the dwell started";
  std::string garbled = numbered(3, "G1 X3");
  garbled[garbled.find('X')] = 'Y';
  // While the dwell runs these wait in the RX ring; then 2 enters the queue, 3 is refused and
  // 4 is flushed with the ring.
  port->send(numbered(2, "G1 X2") + garbled + numbered(4, "G1 X4"));
  const auto replies = port->read_for(1.0);
  const std::vector<std::string> expected = {"ok", "Error:checksum mismatch, Last Line: 2", "Resend: 3", "ok", "ok"};
  EXPECT_EQ(replies, expected) << "the dwell's ok, the refusal of 3 at once, then line 2's ok; none for 4:\n"
                               << joined(replies);
  const std::vector<std::string> log = {"M110 N0", "G4 P400", "G1 X2"};
  EXPECT_EQ(printer->wait_for_log_lines(log.size()), log);
}

TEST_F(VirtualPrinterBuffering, AMoveIsAcknowledgedWhenThePlannerTakesItSoOksWaitForAFullPlanner) {
  start({"--time-scale", "1", "--planner-blocks", "1"});
  // 30 mm at 100 mm/s: 0.3 s each. The first fits the planner at once; the second waits for it.
  port->send(numbered(1, "G1 X30 F6000") + numbered(2, "G1 X0") + numbered(3, "G1 X30"));
  std::vector<double> ok_times;
  const double sent_s = now_s();
  port->read_until([&](const std::string& line) {
    if (is_ok(line)) ok_times.push_back(now_s() - sent_s);
    return ok_times.size() == 3;
  });
  ASSERT_EQ(ok_times.size(), 3u);
  EXPECT_LT(ok_times[0], 0.15) << "the planner had room";
  EXPECT_GT(ok_times[1], 0.25) << "the planner was full until the first move was done";
  EXPECT_GT(ok_times[2] - ok_times[1], 0.25);
}

TEST_F(VirtualPrinterBuffering, AHostSendingTooFarAheadOverrunsTheReceiveRingAndBytesAreLost) {
  start({"--time-scale", "0"});
  port->send(numbered(1, "G4 P300"));
  ASSERT_EQ(printer->wait_for_log_lines(2).back(), "G4 P300");
  // About 400 bytes while the dwell blocks reading: the 128-byte ring overflows.
  std::string burst;
  for (unsigned n = 2; n <= 12; ++n) burst += numbered(n, "G1 X" + std::to_string(n) + ".125 Y20.250 E0.03125");
  port->send(burst);
  port->read_for(1.0);
  const auto log = printer->wait_for_log_lines(13);
  EXPECT_LT(log.size(), 13u) << "every line arrived although the ring cannot hold them";
  EXPECT_EQ(printer->terminate(), 0);
  const std::string stats = read_text(printer->stats);
  const auto at = stats.find("\"rx_overflow_bytes\": ");
  ASSERT_NE(at, std::string::npos) << stats;
  EXPECT_GT(std::stoul(stats.substr(at + 21)), 200u) << stats;
  EXPECT_NE(stats.find("\"most_ring_bytes\": 128,"), std::string::npos) << stats;
}

}  // namespace
}  // namespace nps
