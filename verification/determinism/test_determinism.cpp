// Requirement (issue 12 item 6, SPEC.md §6): the same scene run through `lbdem run` on 1 and on
// 2 OpenMP threads writes byte-identical monitors.csv — for a coupled LBM-DEM scene with bonds
// whose grains the flow carries (verification/restart/scenes/restart_coupled.json: 20 frozen
// steps, then coupled steps that cover and uncover nodes every few steps), the paper-resolution
// sand scene's first steps (scenes/sand_production.json: since its preparation starts with a
// frozen consolidation, these are DEM steps of its 447 bonded grains), and a DEM scene with
// servo-controlled walls (verification/biaxial/scenes/biaxial_quick.json). Short runs
// (--set /stop/steps), every step monitored.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"
#include "reference.hpp"
#include "results.hpp"

namespace {
namespace fs = std::filesystem;

std::vector<std::string> lines_of(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

/// Runs `scene` (a path under the source tree, without .json) for `steps` steps on `threads`
/// threads; returns the lines of its monitors.csv.
std::vector<std::string> run(const std::string& scene, int steps, int threads) {
  const std::string name = scene.substr(scene.rfind('/') + 1);
  const std::string dir = lbdem::verify::Results::results_dir() + "/determinism/" + name + "_" +
                          std::to_string(threads) + "threads";
  fs::remove_all(dir);
  auto r = lbdem::verify::run_lbdem(std::string("run ") + LBDEM_SOURCE_DIR + "/" + scene + ".json --out " +
                                    dir + " --threads " + std::to_string(threads) +
                                    " --no-vtk --no-progress --set /stop/steps=" + std::to_string(steps) +
                                    " --set /output/monitor_interval=0");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return lines_of(dir + "/monitors.csv");
}

void expect_identical(const std::string& scene, int steps) {
  auto& res = lbdem::verify::Results::of("determinism");
  const auto one = run(scene, steps, 1), two = run(scene, steps, 2);
  const std::string name = scene.substr(scene.rfind('/') + 1);
  std::size_t differing = one.size() > two.size() ? one.size() - two.size() : two.size() - one.size();
  for (std::size_t i = 0; i < std::min(one.size(), two.size()); ++i) differing += one[i] != two[i];
  res.expect("monitors.csv rows, " + name + ", " + std::to_string(steps) + " steps", double(one.size()),
             "min_rows");
  res.expect("monitors.csv lines differing, 1 vs 2 threads, " + name, double(differing), "bitwise");
}

TEST(Determinism, CoupledSceneWithBondsOneAndTwoThreads) {
  expect_identical("verification/restart/scenes/restart_coupled", 400);
}

TEST(Determinism, SandProductionFirstStepsOneAndTwoThreads) {
  expect_identical("scenes/sand_production", 40);
}

TEST(Determinism, DemSceneOneAndTwoThreads) {
  expect_identical("verification/biaxial/scenes/biaxial_quick", 400);
}

}  // namespace
