// Runs nps_slice on every case of the bad-input corpus (test/corpus/manifest.yaml): a refusal
// exits 1 naming the input and the problem and leaves no file; a repair exits 0 and says so.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "support/temp_folder.hpp"

namespace nps {
namespace {

const std::string kManifest = std::string(NPS_SOURCE_DIR) + "/test/corpus/manifest.yaml";
const std::string kGenerator = std::string(NPS_SOURCE_DIR) + "/test/corpus/make_corpus.py";

struct CorpusCase {
  std::string name, mesh = "cube20.stl", yaml, profile, output, expect, why;
  std::map<std::string, std::string> set;
  std::vector<std::string> words;
  bool skip_as_root = false;
};

// gtest names a failing case by this instead of dumping its bytes.
void PrintTo(const CorpusCase& c, std::ostream* out) { *out << c.name; }

std::vector<CorpusCase> load_cli_cases() {
  std::vector<CorpusCase> cases;
  for (const YAML::Node& node : YAML::LoadFile(kManifest)) {
    if (node["only"] && node["only"].as<std::string>() != "cli") continue;
    CorpusCase c;
    c.name = node["name"].as<std::string>();
    if (node["mesh"]) c.mesh = node["mesh"].as<std::string>();
    if (node["yaml"]) c.yaml = node["yaml"].as<std::string>();
    if (node["profile"]) c.profile = node["profile"].as<std::string>();
    if (node["output"]) c.output = node["output"].as<std::string>();
    if (node["skip_as_root"]) c.skip_as_root = node["skip_as_root"].as<bool>();
    c.expect = node["expect"].as<std::string>();
    c.why = node["why"].as<std::string>();
    if (node["set"]) c.set = node["set"].as<std::map<std::string, std::string>>();
    if (node["words"]) c.words = node["words"].as<std::vector<std::string>>();
    cases.push_back(c);
  }
  return cases;
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

struct CommandRun {
  int exit_code = -1;
  std::string output;
};

CommandRun run_command(const std::string& command) {
  CommandRun run;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

class Corpus : public ::testing::TestWithParam<CorpusCase> {
 protected:
  // One corpus for all cases: building it once keeps the suite fast.
  static void SetUpTestSuite() {
    folder_ = new testing::TempFolder();
    const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    generated_ = run_command(python + " " + quoted(kGenerator) + " " + quoted(folder_->path()));
  }
  static void TearDownTestSuite() {
    delete folder_;
    folder_ = nullptr;
  }
  static testing::TempFolder* folder_;
  static CommandRun generated_;
};
testing::TempFolder* Corpus::folder_ = nullptr;
CommandRun Corpus::generated_;

TEST_P(Corpus, AnswersAsTheManifestSays) {
  const CorpusCase& c = GetParam();
  ASSERT_EQ(generated_.exit_code, 0) << "make_corpus.py failed: " << generated_.output;
  if (c.skip_as_root && geteuid() == 0) GTEST_SKIP() << "root reads files without permission";
  SCOPED_TRACE(c.name + ": " + c.why);
  const std::string out = c.output.empty() ? folder_->file(c.name + ".gcode") : c.output;
  std::string command = "timeout 120 " + std::string(NPS_CLI) + " " + quoted(folder_->file(c.mesh)) + " -q -o " + quoted(out);
  for (const auto& [key, value] : c.set) command += " --set " + quoted(key + "=" + value);
  if (!c.yaml.empty()) command += " --profile " + quoted(folder_->write(c.name + ".yaml", c.yaml));
  if (!c.profile.empty()) {
    const bool corpus_file = c.profile.find('/') == std::string::npos && std::filesystem::exists(folder_->file(c.profile));
    command += " --profile " + quoted(corpus_file ? folder_->file(c.profile) : c.profile);
  }
  const CommandRun run = run_command(command);
  ASSERT_NE(run.exit_code, 124) << "nps_slice hung (killed after 120 s)";
  for (const std::string& word : c.words)
    EXPECT_NE(run.output.find(word), std::string::npos) << "missing '" << word << "' in: " << run.output;
  EXPECT_EQ(run.output.find("internal error"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(out + ".part")) << "a .part file was left behind";
  if (c.expect == "error") {
    EXPECT_EQ(run.exit_code, 1) << run.output;
    EXPECT_NE(run.output.find("nps_slice: error: "), std::string::npos) << run.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << "a refused job must write no G-code";
    // The message is one readable line, not a dump of what the input held.
    const std::string message = run.output.substr(run.output.find("error: "));
    EXPECT_LT(message.size(), 600u) << message;
  } else {
    ASSERT_EQ(run.exit_code, 0) << run.output;
    std::ifstream gcode(out);
    std::string text((std::istreambuf_iterator<char>(gcode)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\nG1 "), std::string::npos) << "a successful job writes printing moves";
  }
}

INSTANTIATE_TEST_SUITE_P(Manifest, Corpus, ::testing::ValuesIn(load_cli_cases()),
                         [](const ::testing::TestParamInfo<CorpusCase>& info) { return info.param.name; });

TEST(CorpusManifest, HoldsAtLeastFiftyCasesWithUniqueNames) {
  const YAML::Node manifest = YAML::LoadFile(kManifest);
  std::map<std::string, int> names;
  for (const YAML::Node& node : manifest) {
    ++names[node["name"].as<std::string>()];
    EXPECT_TRUE(node["expect"] && node["why"]) << node["name"].as<std::string>() << " lacks expect or why";
  }
  EXPECT_GE(manifest.size(), 50u);
  for (const auto& [name, count] : names) EXPECT_EQ(count, 1) << name << " appears " << count << " times";
}

}  // namespace
}  // namespace nps
