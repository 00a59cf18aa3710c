// stream_gcode: streams a G-code file to the printer driver and waits until it is printed.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <ros/ros.h>

#include "nonplanar_slicer/ros/gcode_streamer.hpp"

namespace {

constexpr const char* kUsage =
    "usage: rosrun nonplanar_slicer stream_gcode FILE [--job-id ID] [--chunk-lines N] [--driver-timeout S]\n"
    "                                              [_chunk_lines:=N] [_resend_after:=S]\n"
    "  Streams FILE on printer/gcode and exits 0 when the driver reports the job done; 1 when the\n"
    "  driver cancels, halts or fails it; 2 for bad arguments, an unreadable file or no driver\n"
    "  (no printer/status within --driver-timeout seconds, default 30).\n";

struct Arguments {
  std::string file;
  std::string job_id;
  std::size_t chunk_lines = 200;
  bool chunk_lines_given = false;
  double driver_timeout_s = 30;
};

// Parses the arguments ROS left; returns an error in words, or "".
std::string ParseArguments(const std::vector<std::string>& args, Arguments& parsed) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const bool has_value = i + 1 < args.size();
    try {
      if (arg == "--job-id" && has_value) {
        parsed.job_id = args[++i];
      } else if (arg == "--chunk-lines" && has_value) {
        const long value = std::stol(args[++i]);
        if (value < 1) return "--chunk-lines must be at least 1, got " + args[i];
        parsed.chunk_lines = static_cast<std::size_t>(value);
        parsed.chunk_lines_given = true;
      } else if (arg == "--driver-timeout" && has_value) {
        parsed.driver_timeout_s = std::stod(args[++i]);
      } else if (arg.rfind("--", 0) == 0) {
        return "unknown option or missing value: " + arg;
      } else if (parsed.file.empty()) {
        parsed.file = arg;
      } else {
        return "one FILE expected, got a second: " + arg;
      }
    } catch (const std::exception&) {
      return "not a number after " + arg + ": " + args[i];
    }
  }
  return parsed.file.empty() ? "no FILE given" : "";
}

// A job id that names the file and is new on every run.
std::string DefaultJobId(const std::string& file) {
  const std::string name = file.substr(file.find_last_of('/') + 1);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                      std::chrono::system_clock::now().time_since_epoch()).count();
  return name + "-" + std::to_string(ms);
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "stream_gcode", ros::init_options::AnonymousName);
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  args.erase(args.begin());
  for (const std::string& arg : args) {
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  Arguments parsed;
  if (const std::string error = ParseArguments(args, parsed); !error.empty()) {
    std::fprintf(stderr, "stream_gcode: %s\n%s", error.c_str(), kUsage);
    return 2;
  }
  std::ifstream in(parsed.file);
  if (!in) {
    std::fprintf(stderr, "stream_gcode: cannot read '%s'\n", parsed.file.c_str());
    return 2;
  }
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  if (parsed.job_id.empty()) parsed.job_id = DefaultJobId(parsed.file);

  if (!ros::master::check()) {
    std::fprintf(stderr, "stream_gcode: no ROS master at %s: start roscore and printer_driver_node first\n",
                 ros::master::getURI().c_str());
    return 2;
  }
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // ~chunk_lines and ~resend_after as the spec names them; --chunk-lines wins over the parameter.
  ros::NodeHandle private_nh("~");
  nonplanar_slicer::GcodeStreamerOptions options;
  int chunk_lines = static_cast<int>(parsed.chunk_lines);
  if (!parsed.chunk_lines_given) private_nh.param("chunk_lines", chunk_lines, chunk_lines);
  private_nh.param("resend_after", options.resend_after_s, options.resend_after_s);
  if (chunk_lines < 1 || !(options.resend_after_s > 0)) {
    std::fprintf(stderr, "stream_gcode: ~chunk_lines must be at least 1 and ~resend_after more than 0 s\n");
    return 2;
  }
  options.chunk_lines = static_cast<std::size_t>(chunk_lines);
  nonplanar_slicer::GcodeStreamer streamer(nh, options);
  streamer.Start(parsed.job_id, lines);
  std::printf("stream_gcode: streaming %zu lines of '%s' as job '%s'\n", lines.size(), parsed.file.c_str(),
              parsed.job_id.c_str());
  std::fflush(stdout);

  // The spinner's thread calls into the streamer: it stops before the streamer is destroyed.
  const int code = [&] {
    using Outcome = nonplanar_slicer::GcodeStreamer::Outcome;
    const auto started = std::chrono::steady_clock::now();
    std::string last_state;
    while (ros::ok()) {
      const Outcome outcome = streamer.outcome();
      if (outcome == Outcome::kDone) {
        std::printf("stream_gcode: job '%s' done: %zu lines printed\n", parsed.job_id.c_str(), lines.size());
        return 0;
      }
      if (outcome == Outcome::kFailed) {
        std::fprintf(stderr, "stream_gcode: %s\n", streamer.failure().c_str());
        return 1;
      }
      const auto status = streamer.last_status();
      if (!status && std::chrono::steady_clock::now() - started > std::chrono::duration<double>(parsed.driver_timeout_s)) {
        std::fprintf(stderr, "stream_gcode: no printer/status after %.0f s: is printer_driver_node running?\n",
                     parsed.driver_timeout_s);
        return 2;
      }
      // Tell the user when the print waits (paused, disconnected, another job).
      if (status) {
        const bool ours = status->job_id == parsed.job_id;
        const bool driver_free = status->state == "idle" || status->state == "done" || status->state == "cancelled";
        const std::string state = ours ? status->state
                                  : driver_free ? ""
                                                : "waiting for job '" + status->job_id + "' (" + status->state + ")";
        if (state != last_state && !state.empty() && state != "printing") {
          std::printf("stream_gcode: %s%s%s\n", state.c_str(), status->message.empty() ? "" : ": ",
                      status->message.c_str());
          std::fflush(stdout);
        }
        last_state = state;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::fprintf(stderr,
                 "stream_gcode: interrupted before job '%s' was done; the driver keeps printing what it has "
                 "and waits for the rest: call /printer/cancel to drop the job\n",
                 parsed.job_id.c_str());
    return 1;
  }();
  spinner.stop();
  return code;
}
