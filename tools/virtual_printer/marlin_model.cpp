// MarlinModel: reading the ring into the queue, executing, answering, and the faults.
#include "virtual_printer/marlin_model.hpp"

#include <algorithm>
#include <limits>

namespace nps::virtual_printer {

namespace {
const char* kHaltedMessage = "Error:Printer halted. kill() called!";
}  // namespace

MarlinModel::MarlinModel(const MarlinModelOptions& options, double now_s,
                         std::function<void(const std::string&)> executed)
    : options_(options),
      executed_(std::move(executed)),
      ring_(options.rx_buffer_bytes),
      faults_(options.faults),
      machine_(options.machine, now_s) {
  options_.command_buffer = std::max<std::size_t>(1, options_.command_buffer);
}

void MarlinModel::receive(std::string_view bytes, double now_s) {
  if (bytes.empty()) return;
  statistics_.bytes_received += bytes.size();
  if (!greeted_) {
    // Marlin greets after a reset; ours waits for a host so the greeting is not lost.
    send("start");
    send("echo:Marlin virtual printer");
    greeted_ = true;
  }
  for (const char byte : bytes) {
    // The emergency parser sees every byte in the UART interrupt, before the ring.
    if (byte == '\n' || byte == '\r') {
      if (halted_ && !wire_line_.empty()) send(kHaltedMessage);
      else if (!halted_ && is_emergency_stop(wire_line_)) emergency_stop();
      wire_line_.clear();
    } else {
      wire_line_.push_back(byte);
    }
    if (halted_) continue;
    if (!ring_.push(byte)) ++statistics_.rx_overflow_bytes;
  }
  statistics_.most_ring_bytes = std::max<std::uint64_t>(statistics_.most_ring_bytes, ring_.size());
  advance(now_s);
}

void MarlinModel::advance(double now_s) {
  if (!halted_) {
    std::vector<std::string> reports;
    machine_.auto_report(now_s, reports);  // M155's, due whatever runs
    for (std::string& line : reports) send(std::move(line));
  }
  while (!halted_) {
    if (running_) {
      std::vector<std::string> lines;
      machine_.advance(now_s, lines);
      for (std::string& line : lines) send(std::move(line));
      if (machine_.running()) return;
      running_ = false;
      if (stalling_) {
        stalling_ = false;
        if (!start_front(now_s)) continue;
      }
      finish_front();
      continue;
    }
    // Marlin's main loop: fill the queue from the ring, then execute the next command.
    fetch_lines(now_s);
    if (queue_.empty()) return;
    if (start_front(now_s)) finish_front();
  }
}

void MarlinModel::fetch_lines(double now_s) {
  while (!halted_ && queue_.size() < options_.command_buffer) {
    std::optional<std::string> raw = ring_.take_line();
    if (!raw) return;
    read_line(*raw, now_s);
  }
}

void MarlinModel::read_line(const std::string& raw, double) {
  const CheckedLine line = checker_.check(raw);
  if (line.verdict == CheckedLine::Verdict::Empty) return;
  if (line.verdict == CheckedLine::Verdict::Refused) {
    if (line.duplicate) ++statistics_.duplicates_refused;
    else if (line.error.rfind("Line Number", 0) == 0) ++statistics_.out_of_order_refused;
    else ++statistics_.checksum_errors;
    refuse(line.error);
    return;
  }
  // Faults hit job lines only: an M110 or an unnumbered line could not be recovered by a resend.
  QueuedLine queued;
  queued.fault_applies = line.number && !line.sets_numbering;
  queued.position = accepted_numbered_;
  if (queued.fault_applies &&
      faults_.garble(static_cast<std::uint32_t>(std::max<std::int64_t>(0, *line.number)), queued.position)) {
    ++statistics_.injected_checksum_errors;
    refuse("checksum mismatch");
    return;
  }
  // Marlin takes the line number as the line enters the queue, long before it executes.
  checker_.accept(line);
  if (line.sets_numbering) faults_.restart_numbering();
  else if (line.number) ++accepted_numbered_;
  queued.lose_ok = queued.fault_applies && faults_.lose_ok(queued.position);
  queued.line = line;
  queue_.push_back(std::move(queued));
  statistics_.most_queued = std::max<std::uint64_t>(statistics_.most_queued, queue_.size());
}

bool MarlinModel::start_front(double now_s) {
  QueuedLine& front = queue_.front();
  if (!stalling_ && front.fault_applies && options_.busy_seconds > 0 && faults_.stall(front.position) &&
      !front.line.command.empty()) {
    // The busy fault runs first, as if the command before took that long.
    ++statistics_.injected_busy_periods;
    stalling_ = true;
    front.fault_applies = false;  // once
    machine_.stall(options_.busy_seconds, now_s);
    running_ = true;
    return false;
  }
  const std::string& command = front.line.command;
  if (!command.empty()) executed_(command);
  ++statistics_.lines_executed;
  if (front.line.number && !front.line.sets_numbering) {
    // The span a host needs for its job: from its first numbered line to its last.
    if (statistics_.numbered_lines_executed++ == 0) statistics_.first_numbered_s = now_s;
    statistics_.last_numbered_s = now_s;
  }
  std::vector<std::string> lines;
  if (command_word(command) == "M115") {
    send_firmware_info();
    ok_extra_.clear();
  } else {
    ok_extra_ = machine_.start(command, now_s, lines);
  }
  for (std::string& line : lines) send(std::move(line));
  // Nothing else runs meanwhile: Marlin's main loop is busy with this command.
  if (!machine_.running() && options_.command_seconds > 0 && !command.empty())
    machine_.stall(options_.command_seconds, now_s);
  running_ = machine_.running();
  return !running_;
}

void MarlinModel::finish_front() {
  const QueuedLine done = std::move(queue_.front());
  const bool disconnect_here = options_.disconnect_at_line && !disconnected_once_ && done.line.number &&
                               *done.line.number == *options_.disconnect_at_line && !done.line.sets_numbering;
  if (disconnect_here) {
    // The link drops as the line finishes: its ok never leaves.
    disconnected_once_ = true;
    disconnect_requested_ = true;
    ++statistics_.injected_disconnects;
  } else if (done.lose_ok) {
    ++statistics_.injected_lost_oks;
  } else {
    // Like Marlin, the ok is sent while the command still holds its queue slot.
    send_ok(ok_extra_, done.line.number);
  }
  queue_.pop_front();
  ok_extra_.clear();
}

void MarlinModel::refuse(const std::string& error) {
  const std::int64_t last = checker_.last_line();
  send("Error:" + error + ", Last Line: " + std::to_string(last));
  send("Resend: " + std::to_string(last + 1));
  send_ok("", std::nullopt);
  statistics_.rx_flushed_bytes += ring_.flush();
}

void MarlinModel::emergency_stop() {
  // Everything received and not yet executed is dropped with the running command.
  queue_.clear();
  running_ = false;
  ring_.flush();
  machine_.halt();
  executed_("M112");
  ++statistics_.lines_executed;
  statistics_.halted = true;
  halted_ = true;
  send(kHaltedMessage);
}

void MarlinModel::send_ok(const std::string& extra, std::optional<std::int64_t> number) {
  if (!extra.empty()) {
    send("ok" + extra);  // M105 answers "ok T:..." itself, without ADVANCED_OK's fields
  } else if (options_.advanced_ok) {
    const std::size_t queue_free = options_.command_buffer - std::min(options_.command_buffer, queue_.size());
    std::string ok = "ok";
    if (number) ok += " N" + std::to_string(*number);
    send(ok + " P" + std::to_string(machine_.planner_free_blocks()) + " B" + std::to_string(queue_free));
  } else {
    send("ok");
  }
  ++statistics_.oks_sent;
}

void MarlinModel::send_firmware_info() {
  send("FIRMWARE_NAME:Marlin 2.1.2 (nps virtual printer) SOURCE_CODE_URL:github.com/MarlinFirmware/Marlin "
       "PROTOCOL_VERSION:1.0 MACHINE_TYPE:nps_virtual EXTRUDER_COUNT:1");
  send(std::string("Cap:ADVANCED_OK:") + (options_.advanced_ok ? "1" : "0"));
  send("Cap:EMERGENCY_PARSER:1");
  send("Cap:AUTOREPORT_TEMP:1");
  send("Cap:EEPROM:0");
}

void MarlinModel::send(std::string line) {
  if (!link_up_) return;
  statistics_.bytes_sent += line.size() + 1;
  output_.push_back(std::move(line));
}

std::vector<std::string> MarlinModel::take_output() {
  std::vector<std::string> lines;
  lines.swap(output_);
  return lines;
}

double MarlinModel::next_event_s(double now_s) const {
  if (halted_) return std::numeric_limits<double>::infinity();
  if (!running_ && !queue_.empty()) return now_s;
  return machine_.next_event_s(now_s);
}

void MarlinModel::on_link_lost() {
  link_up_ = false;
  output_.clear();
  ring_.drop_partial_line();
  wire_line_.clear();
}

bool MarlinModel::take_disconnect_request() {
  const bool requested = disconnect_requested_;
  disconnect_requested_ = false;
  return requested;
}

}  // namespace nps::virtual_printer
