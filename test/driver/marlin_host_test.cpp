// Tests of MarlinHost against a small simulated Marlin: exactly once and in order, whatever the link does.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "nonplanar_slicer/driver/gcode_line.hpp"
#include "nonplanar_slicer/driver/marlin_host.hpp"

namespace nps::driver {
namespace {

// Marlin as the protocol describes it: executes a numbered line only if its checksum is right and
// n == last + 1, answers every line it reads with exactly one ok (unless a fault drops it), handles
// M112 as soon as its bytes arrive. Reads one line per step, so several lines wait in its buffer.
class SimulatedMarlin {
 public:
  bool advanced_ok = false;
  std::map<std::uint32_t, int> garble_receipts;  // line number -> how many receipts arrive garbled
  std::set<std::uint32_t> lose_ok_of;            // executed line numbers whose ok is lost
  std::set<std::uint32_t> lose_refusal_ok_of;    // refused line numbers whose ok is lost (first time)
  std::map<std::uint32_t, int> busy_steps_before;  // line number -> steps of "busy" before executing
  double garble_rate = 0;     // random faults, reproducible through 'random'
  double lose_ok_rate = 0;
  double stall_rate = 0;  // goes silent, as a slow command without keep-alives does
  int stall_steps = 0;
  std::mt19937 random{1};
  std::vector<std::string> executed;
  std::size_t most_lines_waiting = 0;
  std::size_t refusals = 0;

  void receive(const std::string& bytes) {
    if (bytes.find("M112\n") != std::string::npos && !halted_) {
      // The emergency parser acts on the bytes as they arrive, ahead of the lines waiting.
      halted_ = true;
      executed.push_back("M112");
      replies_.push_back("Error:Printer halted. kill() called!");
    }
    input_ += bytes;
    most_lines_waiting = std::max(most_lines_waiting, lines_waiting());
  }

  void step() {
    if (halted_) return;
    if (busy_left_ > 0) {
      if (--busy_left_ % 100 == 0) replies_.push_back("echo:busy: processing");
      if (busy_left_ == 0) execute(busy_n_, busy_command_);
      return;
    }
    if (stall_left_ > 0) {
      if (--stall_left_ == 0) stalled_before_line_ = true;
      return;
    }
    const auto end = input_.find('\n');
    if (end == std::string::npos) return;
    if (!stalled_before_line_ && chance(stall_rate)) {
      stall_left_ = stall_steps;
      return;
    }
    const std::string line = input_.substr(0, end);
    input_.erase(0, end + 1);
    stalled_before_line_ = false;
    read_line(line);
  }

  std::vector<std::string> take_replies() {
    std::vector<std::string> replies(replies_.begin(), replies_.end());
    replies_.clear();
    return replies;
  }

  // A USB link that drops: bytes on the wire are lost both ways, the printer keeps its state.
  void drop_link() {
    input_.clear();
    replies_.clear();
  }

  // A reset: everything is forgotten, and the firmware greets the host.
  void reset() {
    drop_link();
    last_ = 0;
    busy_left_ = 0;
    replies_.push_back("start");
    replies_.push_back("echo:Marlin simulated");
  }

  std::uint32_t last_line() const { return last_; }

 private:
  std::size_t lines_waiting() const { return static_cast<std::size_t>(std::count(input_.begin(), input_.end(), '\n')); }

  void read_line(const std::string& line) {
    if (line.empty() || line[0] != 'N') {
      execute(0, line);
      return;
    }
    const auto space = line.find(' ');
    const auto star = line.rfind('*');
    const std::uint32_t n = static_cast<std::uint32_t>(std::stoul(line.substr(1, space - 1)));
    if (star == std::string::npos) return refuse(n, "No Checksum with line number");
    const bool checksum_right = std::stoi(line.substr(star + 1)) == gcode_checksum(line.substr(0, star));
    int& garbled = garble_receipts[n];
    if (!checksum_right || garbled > 0 || chance(garble_rate)) {
      if (garbled > 0) --garbled;
      return refuse(n, "checksum mismatch");
    }
    if (n != last_ + 1) return refuse(n, "Line Number is not Last Line Number+1");
    const std::string command = line.substr(space + 1, star - space - 1);
    const auto busy = busy_steps_before.find(n);
    if (busy != busy_steps_before.end()) {
      busy_left_ = busy->second;
      busy_n_ = n;
      busy_command_ = command;
      busy_steps_before.erase(busy);
      return;
    }
    execute(n, command);
  }

  void refuse(std::uint32_t n, const std::string& why) {
    ++refusals;
    replies_.push_back("Error:" + why + ", Last Line: " + std::to_string(last_));
    replies_.push_back("Resend: " + std::to_string(last_ + 1));
    if (lose_refusal_ok_of.erase(n) == 0 && !chance(lose_ok_rate)) replies_.push_back(ok_text());
  }

  void execute(std::uint32_t n, const std::string& command) {
    if (command.rfind("M110 N", 0) == 0) {
      last_ = static_cast<std::uint32_t>(std::stoul(command.substr(6)));
    } else if (n != 0) {
      last_ = n;
    }
    executed.push_back(command);
    if (n == 0 || (lose_ok_of.erase(n) == 0 && !chance(lose_ok_rate))) replies_.push_back(ok_text());
  }

  bool chance(double rate) { return rate > 0 && std::uniform_real_distribution<double>(0, 1)(random) < rate; }

  std::string ok_text() const { return advanced_ok ? "ok N" + std::to_string(last_) + " P15 B3" : "ok"; }

  std::string input_;
  std::deque<std::string> replies_;
  std::uint32_t last_ = 0;
  bool halted_ = false;
  int busy_left_ = 0;
  int stall_left_ = 0;
  bool stalled_before_line_ = false;  // one stall per line at most
  std::uint32_t busy_n_ = 0;
  std::string busy_command_;
};

// A job with comments, blank lines and long-running commands; job lines count from 1.
std::vector<std::string> make_job(int moves) {
  std::vector<std::string> job = {";FLAVOR:Marlin", "M140 S60", "M190 S60 ; wait for the bed", "G28",
                                  "", "M109 S210", "G92 E0"};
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

std::vector<std::string> commands_of(const std::vector<std::string>& job) {
  std::vector<std::string> commands = {"M110 N0"};
  for (const std::string& line : job) {
    const std::string command = strip_gcode_comment(line);
    if (!command.empty()) commands.push_back(command);
  }
  return commands;
}

constexpr double kStepS = 0.01;

// Runs host and printer together; 'on_step' may inject link events. Returns the host's events.
template <typename OnStep>
std::vector<HostEvent> run(MarlinHost& host, SimulatedMarlin& printer, const std::vector<std::string>& job,
                           OnStep on_step, int max_steps = 200000) {
  std::vector<HostEvent> events;
  double now = 0;
  host.start_job(now);
  for (std::size_t i = 0; i < job.size(); ++i) {
    EXPECT_EQ(host.enqueue(job[i], static_cast<std::uint32_t>(i + 1)), "") << job[i];
  }
  host.end_of_job();
  for (int step = 0; step < max_steps && host.state() != HostState::Done; ++step) {
    if (!on_step(step, now)) break;
    if (host.state() != HostState::Disconnected) printer.receive(host.take_output(now));
    printer.step();
    for (const std::string& reply : printer.take_replies()) {
      if (host.state() != HostState::Disconnected) host.on_printer_line(reply, now);
    }
    for (HostEvent& event : host.take_events()) events.push_back(std::move(event));
    now += kStepS;
  }
  return events;
}

std::vector<HostEvent> run(MarlinHost& host, SimulatedMarlin& printer, const std::vector<std::string>& job) {
  return run(host, printer, job, [](int, double) { return true; });
}

std::size_t count_kind(const std::vector<HostEvent>& events, HostEvent::Kind kind) {
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [kind](const HostEvent& event) { return event.kind == kind; }));
}

// The properties every fault scenario must keep.
void expect_printed_exactly_once(const MarlinHost& host, const SimulatedMarlin& printer,
                                 const std::vector<std::string>& job, const std::vector<HostEvent>& events) {
  EXPECT_EQ(host.state(), HostState::Done) << to_string(host.state());
  EXPECT_EQ(printer.executed, commands_of(job)) << "the printer must execute each command once, in order";
  EXPECT_EQ(host.acknowledged_job_lines(), job.size()) << "blank and comment lines count as done";
  EXPECT_EQ(host.queued_lines(), 0u);
  std::vector<std::uint32_t> acknowledged;
  for (const HostEvent& event : events) {
    if (event.kind == HostEvent::Kind::Acknowledged) acknowledged.push_back(event.job_line);
    EXPECT_NE(event.kind, HostEvent::Kind::Error) << event.text;
  }
  std::vector<std::uint32_t> expected;
  for (std::size_t i = 0; i < job.size(); ++i) {
    if (!strip_gcode_comment(job[i]).empty()) expected.push_back(static_cast<std::uint32_t>(i + 1));
  }
  EXPECT_EQ(acknowledged, expected) << "each command is acknowledged once, in job order";
  EXPECT_LE(printer.most_lines_waiting, MarlinHostOptions{}.lines_in_flight) << "the window was exceeded";
}

TEST(MarlinHost, CleanLinkPrintsEveryCommandOnceWithTheWindowInUse) {
  MarlinHost host;
  SimulatedMarlin printer;
  const auto job = make_job(200);
  const auto events = run(host, printer, job);
  expect_printed_exactly_once(host, printer, job, events);
  EXPECT_EQ(printer.refusals, 0u);
  EXPECT_EQ(printer.most_lines_waiting, 4u) << "four lines in flight should keep the printer's buffer full";
}

TEST(MarlinHost, OneLineInFlightWaitsForEachOk) {
  MarlinHost host(MarlinHostOptions{1});
  SimulatedMarlin printer;
  const auto job = make_job(30);
  const auto events = run(host, printer, job);
  expect_printed_exactly_once(host, printer, job, events);
  EXPECT_EQ(printer.most_lines_waiting, 1u);
}

TEST(MarlinHost, ChecksumErrorsWithLinesInFlightAreResentOnceEach) {
  MarlinHost host;
  SimulatedMarlin printer;
  // Two neighbours, a line garbled twice, and the very first job line.
  printer.garble_receipts = {{1, 1}, {20, 1}, {21, 1}, {60, 2}, {150, 1}};
  const auto job = make_job(200);
  const auto events = run(host, printer, job);
  expect_printed_exactly_once(host, printer, job, events);
  // Each garbled receipt costs the line itself plus at most the three behind it: a host that
  // rewound on every stale request would cost far more.
  EXPECT_LE(printer.refusals, 6u * 4u) << "stale resend requests must not cause new rewinds";
}

TEST(MarlinHost, LostPlainOksHealThroughTimeoutsWithoutDuplicates) {
  MarlinHost host;
  SimulatedMarlin printer;
  const auto job = make_job(200);
  const std::uint32_t last = static_cast<std::uint32_t>(commands_of(job).size() - 1);
  printer.lose_ok_of = {3, 40, 41, 42, 43, 44, 100, last};
  printer.lose_refusal_ok_of = {};
  const auto events = run(host, printer, job);
  expect_printed_exactly_once(host, printer, job, events);
  EXPECT_GE(count_kind(events, HostEvent::Kind::Warning), 1u) << "a timeout should have been reported";
}

TEST(MarlinHost, LostAdvancedOksHealAtTheNextOk) {
  MarlinHost host;
  SimulatedMarlin printer;
  printer.advanced_ok = true;
  const auto job = make_job(200);
  printer.lose_ok_of = {3, 40, 41, 43, 100, 101, 102};
  const auto events = run(host, printer, job);
  expect_printed_exactly_once(host, printer, job, events);
  EXPECT_EQ(count_kind(events, HostEvent::Kind::Warning), 0u) << "no timeout needed with ADVANCED_OK";
}

TEST(MarlinHost, ChecksumErrorsAndLostOksTogether) {
  for (const bool advanced : {false, true}) {
    MarlinHost host;
    SimulatedMarlin printer;
    printer.advanced_ok = advanced;
    const auto job = make_job(300);
    printer.garble_receipts = {{10, 1}, {11, 1}, {77, 3}, {200, 1}};
    printer.lose_ok_of = {9, 12, 76, 150, 151, 199};
    printer.lose_refusal_ok_of = {11, 78, 201};
    const auto events = run(host, printer, job);
    SCOPED_TRACE(advanced ? "advanced ok" : "plain ok");
    expect_printed_exactly_once(host, printer, job, events);
  }
}

// Runs the job through 'printer' with random faults for many seeds, advanced and plain oks and
// several windows; 'extra_waiting' is how far past the window the printer's buffer may fill.
void expect_exactly_once_under_random_faults(void (*configure)(SimulatedMarlin&), std::size_t extra_waiting) {
  const auto job = make_job(400);
  for (const bool advanced : {false, true}) {
    for (unsigned seed = 1; seed <= 100; ++seed) {
      for (const std::size_t window : {std::size_t{1}, std::size_t{4}, std::size_t{8}}) {
        MarlinHostOptions options;
        options.lines_in_flight = window;
        options.reply_timeout_s = 0.5;
        options.long_command_timeout_s = 2;  // the simulated printer runs them at once
        MarlinHost host(options);
        SimulatedMarlin printer;
        printer.advanced_ok = advanced;
        printer.random.seed(seed);
        configure(printer);
        const auto events = run(host, printer, job);
        SCOPED_TRACE((advanced ? "advanced ok, seed " : "plain ok, seed ") + std::to_string(seed) + ", window " +
                     std::to_string(window));
        ASSERT_EQ(host.state(), HostState::Done);
        ASSERT_EQ(printer.executed, commands_of(job));
        ASSERT_LE(printer.most_lines_waiting, window + extra_waiting);
        ASSERT_EQ(count_kind(events, HostEvent::Kind::Error), 0u);
      }
    }
  }
}

TEST(MarlinHost, RandomChecksumErrorsAndLostOksNeverLoseOrRepeatALineNorOverfillTheWindow) {
  expect_exactly_once_under_random_faults(
      [](SimulatedMarlin& printer) {
        printer.garble_rate = 0.05;
        printer.lose_ok_rate = 0.05;
      },
      0);
}

TEST(MarlinHost, SilentSlowPrinterGetsAtMostTwoLinesBeyondTheWindowAndStillEverythingOnce) {
  // Silent for longer than the reply timeout (no keep-alives): the host cannot tell this from lost
  // oks, so it sends the oldest unconfirmed line again (one line beyond the window); silent for two
  // timeouts, it takes every reply for lost, and with plain oks one more line may stay in flight.
  expect_exactly_once_under_random_faults(
      [](SimulatedMarlin& printer) {
        printer.garble_rate = 0.02;
        printer.lose_ok_rate = 0.02;
        printer.stall_rate = 0.005;
        printer.stall_steps = 80;
      },
      2);
}

TEST(MarlinHost, BusyKeepAlivesKeepALongCommandFromTimingOut) {
  MarlinHost host;
  SimulatedMarlin printer;
  const auto job = make_job(50);
  printer.busy_steps_before = {{3, 2000}, {20, 1200}};  // G28 for 20 s, a move for 12 s
  const auto events = run(host, printer, job);
  expect_printed_exactly_once(host, printer, job, events);
  EXPECT_EQ(count_kind(events, HostEvent::Kind::Warning), 0u) << "busy: processing restarts the timeout";
}

TEST(MarlinHost, DisconnectAndReconnectGoOnFromTheFirstUnacknowledgedLine) {
  for (const bool advanced : {false, true}) {
    MarlinHost host;
    SimulatedMarlin printer;
    printer.advanced_ok = advanced;
    const auto job = make_job(200);
    const auto events = run(host, printer, job, [&](int step, double now) {
      if (step == 300 || step == 301) {
        // The link drops while lines and oks are on the wire; the printer goes on with what it read.
        printer.drop_link();
        if (step == 300) host.on_disconnect(now);
      }
      if (step > 300 && step < 500) EXPECT_EQ(host.take_output(now), "") << "nothing is sent while disconnected";
      if (step == 500) host.on_reconnect(now);
      return true;
    });
    SCOPED_TRACE(advanced ? "advanced ok" : "plain ok");
    expect_printed_exactly_once(host, printer, job, events);
  }
}

TEST(MarlinHost, PrinterRestartMidJobPausesAndSaysSo) {
  MarlinHost host;
  SimulatedMarlin printer;
  const auto job = make_job(100);
  std::size_t executed_at_restart = 0;
  const auto events = run(host, printer, job, [&](int step, double) {
    if (step == 50) {
      executed_at_restart = printer.executed.size();
      printer.reset();
    }
    return step < 2000;
  });
  EXPECT_EQ(host.state(), HostState::Paused);
  EXPECT_EQ(count_kind(events, HostEvent::Kind::PrinterRestarted), 1u);
  EXPECT_EQ(printer.executed.size(), executed_at_restart) << "nothing may be sent to a printer that restarted";
  const auto expected = commands_of(job);
  ASSERT_LT(executed_at_restart, expected.size());
  EXPECT_TRUE(std::equal(printer.executed.begin(), printer.executed.end(), expected.begin()));
}

TEST(MarlinHost, ResumeAfterARestartRenumbersThePrinterAndGoesOn) {
  MarlinHost host;
  SimulatedMarlin printer;
  const auto job = make_job(100);
  const auto events = run(host, printer, job, [&](int step, double) {
    if (step == 50) printer.reset();
    if (step == 300) host.resume();
    return true;
  });
  EXPECT_EQ(host.state(), HostState::Done);
  const auto expected = commands_of(job);
  const auto renumbered = std::find_if(printer.executed.begin() + 1, printer.executed.end(),
                                       [](const std::string& command) { return command.rfind("M110", 0) == 0; });
  ASSERT_NE(renumbered, printer.executed.end()) << "resume should send M110 N<last acknowledged>";
  std::vector<std::string> without_m110(printer.executed.begin(), renumbered);
  without_m110.insert(without_m110.end(), renumbered + 1, printer.executed.end());
  EXPECT_EQ(without_m110, expected);
}

TEST(MarlinHost, EmergencyStopGoesOutAheadOfQueuedLinesAndNothingFollows) {
  MarlinHost host;
  SimulatedMarlin printer;
  const auto job = make_job(200);
  bool stopped = false;
  std::string output_after_stop;
  const auto events = run(host, printer, job, [&](int step, double now) {
    if (step == 60) {
      host.emergency_stop();
      output_after_stop = host.take_output(now);
      printer.receive(output_after_stop);
      stopped = true;
    } else if (stopped) {
      EXPECT_EQ(host.take_output(now), "");
    }
    return step < 400;
  });
  EXPECT_EQ(output_after_stop, "M112\n");
  EXPECT_EQ(host.state(), HostState::Halted);
  EXPECT_EQ(count_kind(events, HostEvent::Kind::Halted), 1u);
  ASSERT_FALSE(printer.executed.empty());
  EXPECT_EQ(printer.executed.back(), "M112") << "no job line may run after the emergency stop";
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

TEST(MarlinHost, ResumeAfterARefusedLineGoesOnWithoutIt) {
  MarlinHost host;
  SimulatedMarlin printer;
  std::vector<std::string> job = make_job(20);
  job.insert(job.begin() + 10, "M117 \xFF");
  double now = 0;
  host.start_job(now);
  for (std::size_t i = 0; i < job.size(); ++i) host.enqueue(job[i], static_cast<std::uint32_t>(i + 1));
  host.end_of_job();
  host.resume();
  for (int step = 0; step < 5000 && host.state() != HostState::Done; ++step, now += kStepS) {
    printer.receive(host.take_output(now));
    printer.step();
    for (const std::string& reply : printer.take_replies()) host.on_printer_line(reply, now);
  }
  EXPECT_EQ(host.state(), HostState::Done);
  job.erase(job.begin() + 10);
  EXPECT_EQ(printer.executed, commands_of(job));
  EXPECT_EQ(host.acknowledged_job_lines(), job.size() + 1);
}

// The following script the printer's side by hand.
std::vector<std::string> lines_of(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

MarlinHost host_after_handshake(const std::vector<std::string>& commands, MarlinHostOptions options = {}) {
  MarlinHost host(options);
  host.start_job(0);
  for (std::size_t i = 0; i < commands.size(); ++i) host.enqueue(commands[i], static_cast<std::uint32_t>(i + 1));
  EXPECT_EQ(host.take_output(0), "M110 N0\n");
  EXPECT_EQ(host.take_output(0), "") << "numbered lines wait for the M110's ok";
  host.on_printer_line("ok", 0);
  return host;
}

TEST(MarlinHost, ResendTrainAfterOneChecksumErrorRewindsOnce) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3", "G1 X4", "G1 X5", "G1 X6"});
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 4u);
  host.on_printer_line("ok", 0);
  EXPECT_EQ(lines_of(host.take_output(0)), std::vector<std::string>{numbered_gcode_line(5, "G1 X5")});
  // Line 2 arrives garbled; 3, 4 and 5 are already on the wire behind it.
  for (const char* reply : {"Error:checksum mismatch, Last Line: 1", "Resend: 2", "ok"}) host.on_printer_line(reply, 0);
  EXPECT_EQ(lines_of(host.take_output(0)), std::vector<std::string>{numbered_gcode_line(2, "G1 X2")});
  for (int refused = 3; refused <= 5; ++refused) {
    for (const char* reply : {"Error:Line Number is not Last Line Number+1, Last Line: 1", "rs 2", "ok"}) {
      host.on_printer_line(reply, 0);
    }
    const auto lines = lines_of(host.take_output(0));
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0].rfind("N" + std::to_string(refused) + " ", 0), 0u)
        << "a stale request must not send line 2 again: " << lines[0];
  }
  EXPECT_EQ(host.acknowledged_job_lines(), 1u);
  for (int line = 2; line <= 5; ++line) host.on_printer_line("ok", 0);
  EXPECT_EQ(host.acknowledged_job_lines(), 5u);
}

TEST(MarlinHost, AResentLineGarbledAgainIsResentAgain) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3"});
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 3u);
  for (const char* reply : {"Error:checksum mismatch, Last Line: 0", "Resend: 1", "ok"}) host.on_printer_line(reply, 0);
  for (int stale = 2; stale <= 3; ++stale) {
    for (const char* reply : {"Error:Line Number is not Last Line Number+1, Last Line: 0", "Resend: 1", "ok"}) {
      host.on_printer_line(reply, 0);
    }
  }
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 3u) << "lines 1 to 3 again, once each";
  for (const char* reply : {"Error:checksum mismatch, Last Line: 0", "Resend: 1", "ok"}) host.on_printer_line(reply, 0);
  const auto again = lines_of(host.take_output(0));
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
  EXPECT_EQ(lines_of(host.take_output(5.3)), std::vector<std::string>{numbered_gcode_line(1, "G1 X1")});
  EXPECT_EQ(count_kind(host.take_events(), HostEvent::Kind::PrinterRestarted), 0u);
}

TEST(MarlinHost, ResendPastTheAcknowledgedLinesMeansThePrinterHasThem) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3", "G1 X4"});
  host.take_output(0);
  for (const char* reply : {"Error:checksum mismatch, Last Line: 3", "Resend: 4", "ok"}) host.on_printer_line(reply, 0);
  EXPECT_EQ(host.acknowledged_job_lines(), 3u) << "lines 1 to 3 were executed, their oks lost";
  EXPECT_EQ(lines_of(host.take_output(0)), std::vector<std::string>{numbered_gcode_line(4, "G1 X4")});
}

TEST(MarlinHost, AdvancedOkConfirmsEveryLineUpToItsNumber) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3", "G1 X4", "G1 X5"});
  host.take_output(0);
  host.on_printer_line("ok N3 P15 B3", 0);
  EXPECT_EQ(host.acknowledged_job_lines(), 3u);
  EXPECT_EQ(host.queued_lines(), 2u);
  EXPECT_EQ(lines_of(host.take_output(0)), std::vector<std::string>{numbered_gcode_line(5, "G1 X5")});
  host.on_printer_line("ok N5 P15 B3", 0);
  EXPECT_EQ(host.acknowledged_job_lines(), 5u) << "the ok of line 4 was lost; line 5's covers it";
}

TEST(MarlinHost, TimeoutResendsTheOldestUnacknowledgedLineLaterForLongCommands) {
  MarlinHost host = host_after_handshake({"G1 X1", "G28", "G1 X3"});
  host.take_output(0);
  host.on_printer_line("ok", 0.1);
  EXPECT_EQ(host.take_output(5.0), "") << "G28 may take minutes without a word";
  host.on_printer_line("echo:busy: processing", 890);
  EXPECT_EQ(host.take_output(1000), "") << "busy restarts the timeout";
  EXPECT_EQ(lines_of(host.take_output(1791)), std::vector<std::string>{numbered_gcode_line(2, "G28")});
  const auto events = host.take_events();
  ASSERT_EQ(count_kind(events, HostEvent::Kind::Warning), 1u);
}

TEST(MarlinHost, PlainTimeoutIsTheShortOne) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2"});
  host.take_output(0);
  host.on_printer_line("ok", 1);  // the ok of line 2 is lost
  EXPECT_EQ(host.take_output(5.9), "");
  EXPECT_EQ(lines_of(host.take_output(6.1)), std::vector<std::string>{numbered_gcode_line(2, "G1 X2")});
  host.on_printer_line("Error:Line Number is not Last Line Number+1, Last Line: 2", 6.2);
  host.on_printer_line("Resend: 3", 6.2);
  host.on_printer_line("ok", 6.2);
  EXPECT_EQ(host.acknowledged_job_lines(), 2u);
}

TEST(MarlinHost, PauseSendsNothingNewResumeGoesOnCancelDropsTheQueue) {
  MarlinHost host = host_after_handshake({"G1 X1", "G1 X2", "G1 X3", "G1 X4", "G1 X5", "G1 X6"});
  EXPECT_EQ(lines_of(host.take_output(0)).size(), 4u);
  host.pause();
  EXPECT_EQ(host.state(), HostState::Paused);
  host.on_printer_line("ok", 0);
  host.on_printer_line("ok", 0);
  EXPECT_EQ(host.acknowledged_job_lines(), 2u) << "lines already sent still complete";
  EXPECT_EQ(host.take_output(100), "") << "paused: nothing new, not even after a long silence";
  host.resume();
  EXPECT_EQ(lines_of(host.take_output(100)),
            (std::vector<std::string>{numbered_gcode_line(5, "G1 X5"), numbered_gcode_line(6, "G1 X6")}));
  host.cancel();
  EXPECT_EQ(host.state(), HostState::Cancelled);
  EXPECT_EQ(host.queued_lines(), 0u);
  EXPECT_EQ(host.take_output(200), "");
  EXPECT_NE(host.enqueue("G1 X7", 7), "") << "a cancelled job takes no lines";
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
