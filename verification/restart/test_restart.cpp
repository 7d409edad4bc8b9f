// Requirement (issue 12 items 4 and 6, SPEC.md §6): N steps in one go and N/2 steps, a
// checkpoint, a restart and N/2 more give byte-identical outputs — monitors.csv (every step),
// the VTK snapshots and PVD lists, and the final checkpoint itself (the whole state) — for a
// DEM scene with bonds and servo walls (restart_biaxial: the restart lies after the bond
// installation, during bond breaks) and for a coupled scene with bonds and grains moving
// through the lattice (restart_coupled: in the coupled stage, and inside the frozen stage
// before the remap), and sand_production's coarse scene across its excavation and through its held spin-up.
// SIGTERM mid-run: the run finishes its step, writes a checkpoint and summary.json "interrupted", exits 143;
// the restart completes and matches the run that was not interrupted.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "readers.hpp"
#include "restart_runs.hpp"

namespace {
using lbdem::verify::Results;
using namespace restart_test;

/// One go to `steps`, then `first` steps + restart to `steps`; every file compared.
void expect_identical(const std::string& name, int steps, int first, const std::string& label,
                      const std::string& extra = "") {
  auto& res = Results::of("restart");
  std::string folder = name;
  for (char& ch : folder)
    if (ch == '/') ch = '_';
  const std::string whole = fresh(folder + "_whole_" + std::to_string(first)),
                    split = fresh(folder + "_split_" + std::to_string(first));
  auto a = run(name, "--out " + whole, steps, extra);
  ASSERT_EQ(a.exit_code, 0) << a.output;
  auto b = run(name, "--out " + split, first, extra);
  ASSERT_EQ(b.exit_code, 0) << b.output;
  auto c = run(name, "--restart " + split, steps, extra);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto summary = lbdem::verify::read_json(split + "/summary.json");
  EXPECT_EQ(summary.value("restarted_from_step", -1), first);
  res.expect("monitors.csv rows, " + label,
             double(lbdem::verify::read_csv_columns(whole + "/monitors.csv")[0].size()), "min_rows");
  res.expect("files differing (monitors.csv, VTK, PVD, checkpoint), " + label, differing_files(whole, split),
             "bitwise");
  res.expect("checkpoint bytes differing at the end, " + label,
             double(contents(whole + "/checkpoint.bin") != contents(split + "/checkpoint.bin")), "bitwise");
}

TEST(Restart, BiaxialWithBondsHalfAndHalf) {
  expect_identical("restart_biaxial", 1000, 500, "restart_biaxial 1000 = 500 + 500 steps");
}

TEST(Restart, CoupledWithBondsHalfAndHalf) {
  expect_identical("restart_coupled", 600, 300, "restart_coupled 600 = 300 + 300 steps");
}

TEST(Restart, CoupledFromInsideTheFrozenStage) {
  expect_identical("restart_coupled", 200, 10, "restart_coupled 200 = 10 (frozen) + 190 steps");
}

TEST(Restart, SandProductionCoarseThroughTheHeldSpinUp) {
  // Issue 12 item 4's coupled scene with bonds: sand_production's coarse variant, restarted in
  // the middle of the held flow spin-up — after the excavation, so the checkpoint holds fewer
  // discs than the scene makes (DemSystem::remove_particles) — and run on into the loading
  // stage. The flux window shortened to 0.1 s (the spin-up then ends at step 1295, not 1889;
  // with the loading walls DEM-only since findings.md session 5) keeps the fast tier short; 49
  // steps of loading stay below the Mach bound at the paper's δx/δt
  // (reference-data/sand_production/findings.md).
  expect_identical("sand_production/sand_coarse", 1344, 700,
                   "sand_coarse 1344 = 700 (held spin-up, excavated) + 644 into the loading",
                   "--set /loading/2/flux_window=0.1");
}

TEST(Restart, SandProductionCoarseAcrossTheExcavation) {
  // Restarted inside the intact sample's consolidation (step 100) and run across the bond
  // installation and the excavation (step 130): the restarted run deletes the same discs.
  expect_identical("sand_production/sand_coarse", 200, 100,
                   "sand_coarse 200 = 100 (consolidation) + 100 across the excavation",
                   "--set /output/monitor_interval=0");
}

TEST(Restart, SigtermCheckpointsAndTheRestartMatches) {
  auto& res = Results::of("restart");
  const int steps = 1500;
  const std::string whole = fresh("sigterm_whole"), killed = fresh("sigterm_killed");
  auto a = run("restart_coupled", "--out " + whole, steps, "--no-vtk");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  // SIGTERM once monitors.csv has 100 rows (the run then is about 100 of 1500 steps in).
  const std::string cmd =
      lbdem::verify::lbdem_binary() + " run " + scene("restart_coupled") + " --out " + killed +
      " --threads 1 --no-progress --no-vtk --checkpoint-interval 1e9 --set /stop/steps=" +
      std::to_string(steps) + " 2>&1 & pid=$!; while kill -0 $pid 2>/dev/null && [ \"$(wc -l < " + killed +
      "/monitors.csv 2>/dev/null || echo 0)\" -lt 100 ]; do sleep 0.01; done; " +
      "kill -TERM $pid; wait $pid; echo \"exit=$?\"";
  const auto k = lbdem::verify::run_command(cmd);
  res.expect_against("exit code after SIGTERM (128 + 15)",
                     k.output.find("exit=143") != std::string::npos ? 143 : -1, 143, "exact");
  const auto summary = lbdem::verify::read_json(killed + "/summary.json");
  EXPECT_EQ(summary.value("status", ""), "interrupted") << k.output;
  EXPECT_EQ(summary.value("signal", ""), "SIGTERM");
  const auto stopped = summary.value("steps", 0);
  EXPECT_GT(stopped, 0);
  EXPECT_LT(stopped, steps);
  std::printf("the SIGTERM run stopped after step %d of %d\n", int(stopped), steps);  // varies: not a figure
  auto c = run("restart_coupled", "--restart " + killed, steps, "--no-vtk");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  res.expect("files differing after SIGTERM + restart, restart_coupled 1500 steps",
             differing_files(whole, killed), "bitwise");
}

}  // namespace
