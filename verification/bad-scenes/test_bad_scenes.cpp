// Requirement: `lbdem check` rejects each scene in verification/bad-scenes/scenes/ with exit
// code 2 and the message fragment listed in cases.json (the JSON path and the rule), never
// crashing; every scene shipped in scenes/ is accepted with exit code 0.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "results.hpp"

namespace {

struct CommandResult {
  int exit_code = -1;
  std::string output;
};

CommandResult run_check(const std::string& scene) {
  const char* bin = std::getenv("LBDEM_BINARY");
  EXPECT_NE(bin, nullptr) << "LBDEM_BINARY not set (run through ctest)";
  std::string cmd = std::string(bin ? bin : "lbdem") + " check '" + scene + "' 2>&1";
  CommandResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

const std::string kDir = std::string(LBDEM_SOURCE_DIR) + "/verification/bad-scenes";

TEST(BadScenes, EachIsRejectedWithExitCode2AndItsMessage) {
  std::ifstream in(kDir + "/cases.json");
  ASSERT_TRUE(in) << "missing cases.json";
  auto cases = nlohmann::json::parse(in);
  ASSERT_GE(cases.size(), 25u) << "the issue asks for at least 25 invalid scenes";
  int matched = 0;
  for (const auto& c : cases) {
    const std::string file = c.at("file");
    const std::string fragment = c.at("fragment");
    auto r = run_check(kDir + "/scenes/" + file);
    EXPECT_EQ(r.exit_code, 2) << file << " printed:\n" << r.output;
    EXPECT_NE(r.output.find(fragment), std::string::npos)
        << file << ": expected the fragment \"" << fragment << "\" in:\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n') >= 1, true);
    if (r.exit_code == 2 && r.output.find(fragment) != std::string::npos) ++matched;
  }
  auto& res = lbdem::verify::Results::of("bad_scenes");
  res.record("invalid scenes rejected with exit 2 and their message", matched, double(cases.size()),
             "all", matched == int(cases.size()), "scenes",
             "each scene names the JSON path and the rule it breaks (cases.json)");
}

TEST(BadScenes, ShippedScenesAreAccepted) {
  int accepted = 0, total = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(LBDEM_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    ++total;
    auto r = run_check(entry.path().string());
    EXPECT_EQ(r.exit_code, 0) << entry.path() << ":\n" << r.output;
    if (r.exit_code == 0) ++accepted;
  }
  EXPECT_GT(total, 0);
  lbdem::verify::Results::of("bad_scenes")
      .record("shipped scenes accepted by lbdem check", accepted, total, "all", accepted == total, "scenes");
}

}  // namespace
