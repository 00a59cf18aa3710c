// Tests of MarlinHost against the virtual printer's Marlin model: exactly once and in order, never overrunning it.
#include "nonplanar_slicer/driver/marlin_host.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "printer_link_simulation.hpp"

namespace nps::driver {
namespace {

using testing::PrinterLinkSimulation;
namespace vp = nps::virtual_printer;

// A job with comments, blank lines, heating and homing; job lines count from 1. Moves have no F, so
// they run at Marlin's 25 mm/s start feed rate: 10 to 40 mm take 0.4 to 1.6 s at time scale 1.
std::vector<std::string> make_job(int moves) {
  std::vector<std::string> job = {";FLAVOR:Marlin", "M140 S60", "M190 S60 ; wait for the bed", "G28", "",
                                  "M109 S210",      "G92 E0"};
  for (int i = 0; i < moves; ++i) {
    if (i % 25 == 0) job.push_back(";LAYER_CHANGE");
    std::ostringstream move;
    move << "G1 X" << (i % 50) << "." << (i % 7) << " Y" << (i * 3 % 40) << " E" << i * 0.05 << " (p)";
    job.push_back(move.str());
  }
  job.push_back("M104 S0");
  job.push_back("; end");
  return job;
}

// The commands of 'job' as a Marlin host sends them, judged here without the driver's code: ';'
// comments and '(...)' blocks go, blank lines are not sent.
std::vector<std::string> commands_of(const std::vector<std::string>& job) {
  std::vector<std::string> commands;
  for (std::string line : job) {
    line = line.substr(0, line.find(';'));
    for (auto open = line.find('('); open != std::string::npos; open = line.find('(')) {
      line.erase(open, line.find(')', open) - open + 1);
    }
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    commands.push_back(line.substr(first, line.find_last_not_of(" \t") - first + 1));
  }
  return commands;
}

std::vector<std::uint32_t> command_job_lines(const std::vector<std::string>& job) {
  std::vector<std::uint32_t> lines;
  for (std::size_t i = 0; i < job.size(); ++i) {
    if (!commands_of({job[i]}).empty()) lines.push_back(static_cast<std::uint32_t>(i + 1));
  }
  return lines;
}

std::size_t count_kind(const std::vector<HostEvent>& events, HostEvent::Kind kind) {
  return static_cast<std::size_t>(std::count_if(
      events.begin(), events.end(), [kind](const HostEvent& event) { return event.kind == kind; }));
}

vp::MarlinModelOptions printer_options(double time_scale, bool advanced_ok = false) {
  vp::MarlinModelOptions options;
  options.advanced_ok = advanced_ok;
  options.machine.time_scale = time_scale;
  options.machine.heat_rate_c_per_s = 100;
  options.machine.home_seconds = 0.05;
  options.machine.busy_interval_s = 0.2;
  options.busy_seconds = 1.0;
  return options;
}

MarlinHostOptions host_options(std::size_t lines_in_flight) {
  MarlinHostOptions options;
  options.lines_in_flight = lines_in_flight;
  options.reply_timeout_s = 0.5;
  options.long_command_timeout_s = 3;
  return options;
}

// What every scenario must keep: each command executed once, in order; each acknowledged once, in
// order; the printer's RX ring never overrun; the job done.
void expect_printed_exactly_once(const MarlinHost& host, const PrinterLinkSimulation& link,
                                 const std::vector<std::string>& job) {
  EXPECT_EQ(host.state(), HostState::Done) << to_string(host.state()) << " after " << link.now_s() << " s";
  const auto executed = link.job_commands_executed();
  const auto expected = commands_of(job);
  EXPECT_TRUE(executed == expected) << "the printer must execute each command once, in order: it executed "
                                    << executed.size() << " of " << expected.size();
  EXPECT_EQ(host.acknowledged_job_lines(), job.size()) << "blank and comment lines count as done";
  std::vector<std::uint32_t> acknowledged;
  for (const HostEvent& event : link.events) {
    if (event.kind == HostEvent::Kind::Acknowledged) acknowledged.push_back(event.job_line);
    EXPECT_NE(event.kind, HostEvent::Kind::Error) << event.text;
  }
  EXPECT_TRUE(acknowledged == command_job_lines(job)) << "each command is acknowledged once, in job order";
  EXPECT_EQ(link.printer_statistics().rx_overflow_bytes, 0u) << "the host sent more than the RX ring holds";
  EXPECT_LE(link.printer_statistics().most_queued, 4u);
}

TEST(MarlinHost, PrinterBoundJobFillsTheQueueAndPrintsEveryCommandOnce) {
  MarlinHost host(host_options(4));
  PrinterLinkSimulation link(host, printer_options(0.02));
  const auto job = make_job(300);
  link.print(job);
  expect_printed_exactly_once(host, link, job);
  // Marlin reads the ring only between commands, and the line that the last ok let out is still on
  // the wire then: four lines in flight keep three in the queue.
  EXPECT_GE(link.printer_statistics().most_queued, 3u) << "four lines in flight should keep the queue full";
  EXPECT_GT(link.now_s(), 3.3) << "heating (2.3 s) and 300 moves of several ms: the printer is the bottleneck";
  EXPECT_EQ(link.printer_statistics().checksum_errors + link.printer_statistics().out_of_order_refused, 0u);
}

TEST(MarlinHost, WireBoundJobNeverSendsMoreThanTheRxRingHolds) {
  for (const std::size_t window : {1, 2, 4}) {
    MarlinHost host(host_options(window));
    PrinterLinkSimulation link(host, printer_options(0));
    const auto job = make_job(300);
    link.print(job);
    SCOPED_TRACE("window " + std::to_string(window));
    expect_printed_exactly_once(host, link, job);
    EXPECT_LE(link.printer_statistics().most_ring_bytes, 128u);
  }
}

TEST(MarlinHost, TheHostAsksM115AndReportsWhatTheFirmwareCanDo) {
  for (const bool advanced : {false, true}) {
    MarlinHost host(host_options(4));
    PrinterLinkSimulation link(host, printer_options(0, advanced));
    link.print(make_job(10));
    ASSERT_TRUE(host.capabilities().answered);
    EXPECT_NE(host.capabilities().firmware_name.find("Marlin"), std::string::npos) << host.capabilities().firmware_name;
    EXPECT_EQ(host.capabilities().advanced_ok, advanced);
    EXPECT_EQ(host.capabilities().emergency_parser, true);
    const auto info = std::find_if(link.events.begin(), link.events.end(),
                                   [](const HostEvent& e) { return e.kind == HostEvent::Kind::Info; });
    ASSERT_NE(info, link.events.end());
    EXPECT_NE(info->text.find(advanced ? "ADVANCED_OK on" : "ADVANCED_OK off"), std::string::npos) << info->text;
  }
}

TEST(MarlinHost, HeatingWithTemperatureReportsNeverStallsTheStreamWithOneLineInFlight) {
  MarlinHost host(host_options(1));
  auto options = printer_options(0.001);
  options.machine.heat_rate_c_per_s = 20;  // M190 S60 and M109 S210: about 2 s and 10 s
  PrinterLinkSimulation link(host, options);
  const auto job = make_job(100);
  bool seen_heating = false;
  link.print(job, 600, [&](double) {
    const Temperatures& t = host.temperatures();
    if (t.hotend_target == 210 && t.hotend > 50 && t.hotend < 190) seen_heating = true;
    return true;
  });
  expect_printed_exactly_once(host, link, job);
  EXPECT_TRUE(seen_heating) << "the host should show the temperatures while M109 waits";
  EXPECT_EQ(count_kind(link.events, HostEvent::Kind::Warning), 0u) << "reports keep M109 from timing out";
  EXPECT_LT(link.now_s(), 20.0) << "nothing waits long after the heaters are hot";
}

TEST(MarlinHost, ChecksumErrorsWhileEarlierLinesWaitInTheQueueAreResentAndCountedExactly) {
  for (const bool advanced : {false, true}) {
    for (const std::size_t window : {1, 2, 4}) {
      MarlinHost host(host_options(window));
      auto options = printer_options(0.005, advanced);
      options.faults.checksum_error_lines = {1, 20, 21, 60, 150, 151, 152};
      options.faults.checksum_error_rate = 0.02;
      PrinterLinkSimulation link(host, options);
      const auto job = make_job(300);
      link.print(job);
      SCOPED_TRACE(std::string(advanced ? "advanced ok" : "plain ok") + ", window " + std::to_string(window));
      expect_printed_exactly_once(host, link, job);
      EXPECT_GE(link.printer_statistics().injected_checksum_errors, 7u);
      // A host that lost track of the oks waits for a timeout: none may be needed here.
      EXPECT_EQ(count_kind(link.events, HostEvent::Kind::Warning),
                link.printer_statistics().injected_checksum_errors) << "one warning per garbled line, no timeouts";
    }
  }
}

TEST(MarlinHost, LostOksHealWithinAboutTheReplyTimeoutWithoutExecutingALineTwice) {
  for (const bool advanced : {false, true}) {
    for (const std::size_t window : {1, 2, 4}) {
      MarlinHost host(host_options(window));
      auto options = printer_options(0.002, advanced);
      options.faults.lost_ok_rate = 0.02;
      PrinterLinkSimulation link(host, options);
      const auto job = make_job(300);
      link.print(job);
      SCOPED_TRACE(std::string(advanced ? "advanced ok" : "plain ok") + ", window " + std::to_string(window));
      expect_printed_exactly_once(host, link, job);
      const auto lost = link.printer_statistics().injected_lost_oks;
      EXPECT_GE(lost, 3u);
      // Each lost ok may cost one reply timeout (0.5 s) at most, on top of the clean run.
      MarlinHost clean_host(host_options(window));
      PrinterLinkSimulation clean(clean_host, printer_options(0.002, advanced));
      clean.print(job);
      EXPECT_LT(link.now_s(), clean.now_s() + 0.6 * static_cast<double>(lost) + 0.5);
    }
  }
}

// Runs the job with random faults for many seeds, plain and advanced oks and three windows.
void expect_exactly_once_under_random_faults(double busy_interval_s) {
  const auto job = make_job(300);
  for (const bool advanced : {false, true}) {
    for (unsigned seed = 1; seed <= 25; ++seed) {
      for (const std::size_t window : {std::size_t{1}, std::size_t{2}, std::size_t{4}}) {
        MarlinHost host(host_options(window));
        auto options = printer_options(seed % 2 ? 0.003 : 0.0, advanced);
        options.faults.seed = seed;
        options.faults.checksum_error_rate = 0.03;
        options.faults.lost_ok_rate = 0.03;
        options.faults.busy_rate = 0.01;
        options.machine.busy_interval_s = busy_interval_s;
        PrinterLinkSimulation link(host, options);
        link.print(job);
        SCOPED_TRACE((advanced ? "advanced ok, seed " : "plain ok, seed ") + std::to_string(seed) + ", window " +
                     std::to_string(window));
        ASSERT_EQ(host.state(), HostState::Done);
        ASSERT_TRUE(link.job_commands_executed() == commands_of(job));
        ASSERT_EQ(link.printer_statistics().rx_overflow_bytes, 0u);
        ASSERT_EQ(count_kind(link.events, HostEvent::Kind::Error), 0u);
      }
    }
  }
}

TEST(MarlinHost, RandomChecksumErrorsLostOksAndBusyPeriodsNeverLoseOrRepeatALine) {
  expect_exactly_once_under_random_faults(0.2);
}

TEST(MarlinHost, ASilentSlowPrinterIsNeverOverrunAndStillGetsEverythingOnce) {
  // Busy periods of 1 s without keep-alives: longer than the reply timeout, so the host cannot
  // tell them from lost oks; its M105 poll must not overrun the printer either.
  expect_exactly_once_under_random_faults(1e6);
}

TEST(MarlinHost, BusyKeepAlivesKeepALongCommandFromTimingOut) {
  MarlinHost host(host_options(4));
  PrinterLinkSimulation link(host, printer_options(0.001));
  auto job = make_job(50);
  job.insert(job.begin() + 20, "G4 S8");  // eight reply timeouts, with "echo:busy: processing"
  link.print(job);
  expect_printed_exactly_once(host, link, job);
  EXPECT_EQ(count_kind(link.events, HostEvent::Kind::Warning), 0u) << "busy: processing restarts the timeout";
}

TEST(MarlinHost, DisconnectAndReconnectGoOnFromTheFirstLineNotTaken) {
  for (const bool advanced : {false, true}) {
    for (const std::size_t window : {1, 4}) {
      MarlinHost host(host_options(window));
      auto options = printer_options(0.003, advanced);
      options.disconnect_at_line = 120;
      PrinterLinkSimulation link(host, options);
      bool disconnected = false;
      const auto job = make_job(300);
      link.print(job, 600, [&](double) {
        if (host.state() == HostState::Disconnected) disconnected = true;
        return true;
      });
      SCOPED_TRACE(std::string(advanced ? "advanced ok" : "plain ok") + ", window " + std::to_string(window));
      EXPECT_TRUE(disconnected);
      expect_printed_exactly_once(host, link, job);
    }
  }
}

TEST(MarlinHost, PrinterRestartMidJobPausesAndResumeRenumbersAndGoesOn) {
  MarlinHost host(host_options(4));
  PrinterLinkSimulation link(host, printer_options(0.003));
  const auto job = make_job(200);
  std::size_t executed_at_restart = 0;
  link.print(job, 5, [&](double now) {
    if (executed_at_restart == 0 && link.job_commands_executed().size() > 60) {
      executed_at_restart = link.job_commands_executed().size();
      link.restart_printer();
    }
    return now < 4;
  });
  EXPECT_EQ(host.state(), HostState::Paused);
  EXPECT_EQ(count_kind(link.events, HostEvent::Kind::PrinterRestarted), 1u);
  EXPECT_EQ(link.job_commands_executed().size(), executed_at_restart) << "nothing may run on a printer that restarted";
  host.resume();
  link.run_until([&] { return host.state() == HostState::Done; }, 60);
  EXPECT_EQ(host.state(), HostState::Done);
  const auto expected = commands_of(job);
  const auto executed = link.job_commands_executed();
  // The lines in the printer's queue when it restarted were lost with it; the host confirmed only
  // what was executed, so nothing is missing, and lines it had not confirmed may run again.
  ASSERT_GE(executed.size(), expected.size());
  EXPECT_LE(executed.size(), expected.size() + 4);
  EXPECT_TRUE(std::equal(expected.begin(), expected.begin() + static_cast<long>(executed_at_restart), executed.begin()));
  EXPECT_TRUE(std::equal(expected.rbegin(), expected.rend() - static_cast<long>(executed_at_restart), executed.rbegin()));
  EXPECT_NE(std::find_if(link.executed.begin(), link.executed.end(),
                         [](const std::string& c) { return c.rfind("M110 N", 0) == 0 && c != "M110 N0"; }),
            link.executed.end())
      << "resume should send M110 N<last acknowledged>";
}

TEST(MarlinHost, EmergencyStopGoesOutAheadOfQueuedLinesAndNothingFollows) {
  MarlinHost host(host_options(4));
  PrinterLinkSimulation link(host, printer_options(0.01));
  const auto job = make_job(200);
  link.print(job, 30, [&](double) { return link.job_commands_executed().size() < 40; });
  host.emergency_stop();
  link.run_until([] { return false; }, 2);
  EXPECT_EQ(host.state(), HostState::Halted);
  EXPECT_EQ(count_kind(link.events, HostEvent::Kind::Halted), 1u);
  ASSERT_FALSE(link.executed.empty());
  EXPECT_EQ(link.executed.back(), "M112") << "no job line may run after the emergency stop";
  EXPECT_LT(link.job_commands_executed().size(), 50u);
}

TEST(MarlinHost, ANewJobAfterACancelWaitsForTheOldOneToDrainThenPrintsExactly) {
  MarlinHost host(host_options(4));
  PrinterLinkSimulation link(host, printer_options(0.01));
  link.print(make_job(200), 30, [&](double) { return link.job_commands_executed().size() < 50; });
  host.cancel();
  const std::size_t before = link.job_commands_executed().size();
  const auto job = make_job(40);
  link.print(job);
  EXPECT_EQ(host.state(), HostState::Done);
  const auto executed = link.job_commands_executed();
  const auto expected = commands_of(job);
  ASSERT_GE(executed.size(), before + expected.size());
  EXPECT_LE(executed.size() - expected.size() - before, 4u) << "at most the old job's queued lines finish";
  EXPECT_TRUE(std::equal(expected.rbegin(), expected.rend(), executed.rbegin())) << "the new job runs whole";
}

TEST(MarlinHost, ResumeAfterARefusedLineGoesOnWithoutIt) {
  MarlinHost host(host_options(4));
  PrinterLinkSimulation link(host, printer_options(0.001));
  std::vector<std::string> job = make_job(20);
  job.insert(job.begin() + 10, "M117 \xFF");
  link.print(job, 1);
  EXPECT_EQ(host.state(), HostState::Paused);
  ASSERT_EQ(link.enqueue_errors.size(), 1u);
  host.resume();
  link.run_until([&] { return host.state() == HostState::Done; }, 60);
  EXPECT_EQ(host.state(), HostState::Done);
  job.erase(job.begin() + 10);
  EXPECT_TRUE(link.job_commands_executed() == commands_of(job));
  EXPECT_EQ(host.acknowledged_job_lines(), job.size() + 1);
}

}  // namespace
}  // namespace nps::driver
