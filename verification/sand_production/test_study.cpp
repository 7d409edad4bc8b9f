// Requirement (issue 10 items 3-4 and verification 1-6; paper §4.2, Figs. 10-13; SPEC.md §3):
// one command, verification/sand_production/study.py, runs the paper's seven distinct runs
// (three bond strengths at dp/dx = 2.86 Pa/m; 0.286 and 0.572 Pa/m for 0.0078 N and 0.078 N) on
// the coarse scene at δt/32 with MRT (τ = 0.5039: the paper's δx/δt cannot hold Mach 0.1 through
// the bond failure bursts, reference-data/sand_production/findings.md §3; δt/32 holds them at
// 0.047-0.096 over the seven runs, findings.md session 13) with force_averaging 2 (the period-2
// force mode near τ = ½, findings.md session 5), in parallel, draws Figs. 10-13 and evaluates the
// findings, and runs the seven again for three jittered seeds through ci/ensemble.py (seeds.py:
// findings 1, 2, 4 and 5 over the seeds). Asserted: every run gets through the preparation into
// the loading and the report holds each finding and the seed ensemble's. Whether a run reaches the study's strain or stops on the
// runtime Mach bound (exit 3) is reported, as are the findings themselves — the paper's claims,
// met or not (informative rows with the measured figures), never tuned to pass.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "readers.hpp"
#include "results.hpp"

namespace {
using lbdem::verify::Results;

/// Runs study.py with `args` into `out` (its log beside it); the exit status.
int study(const std::string& args, const std::string& out) {
  const char* binary = std::getenv("LBDEM_BINARY");
  if (!binary) return -1;
  std::system(("mkdir -p '" + out + "'").c_str());
  return std::system(("/usr/bin/python3 " + std::string(LBDEM_SOURCE_DIR) + "/verification/sand_production/study.py " +
                      args + " --out '" + out + "' --lbdem " + binary + " > '" + out + ".log' 2>&1")
                         .c_str());
}

/// Each finding of `by_mode` ({dt mode: {name: {"met": ...}}}) as an informative row: 1 met, 0 not
/// met, nan not evaluated, its detail in the note.
void report_findings(Results& res, const nlohmann::json& by_mode, const std::string& label) {
  for (const auto& [mode, findings] : by_mode.items())
    for (const auto& [name, f] : findings.items()) {
      if (!f.is_object()) continue;  // the seed findings' list of seeds
      const double met = f["met"].is_boolean() ? (f["met"].get<bool>() ? 1.0 : 0.0) : NAN;
      res.inform(label + name + " (" + mode + " dt): 1 met, 0 not met, nan not evaluated", met, "",
                 f.dump().substr(0, 600));
    }
}

/// Every run's figures and every finding of a study report, informative; asserted: every run
/// got through the preparation into the loading.
void report_study(Results& res, const nlohmann::json& report, const std::string& prefix) {
  int complete = 0;
  for (const auto& run : report["runs"]) {
    const std::string id = prefix + std::string(run["id"]);
    const auto s = run.value("summary", nlohmann::json::object());
    complete += s.contains("strain_reached") && s["strain_reached"].is_number() &&
                s["strain_reached"].get<double>() > 0;
    res.inform(id + ": exit code", run["exit_code"].is_number() ? run["exit_code"].get<double>() : NAN);
    res.inform(id + ": wall time (nice, shared machine)", run["wall_s"].get<double>(), "s");
    for (const char* key :
         {"first_break_strain", "breaks_at_0.024", "breaks_end", "produced_at_0.024", "produced_end",
          "max_mach_run", "max_grain_speed_loading", "mass_change_per_1000_loading",
          "mass_stepped_per_1000_spin_up", "mass_stepped_per_1000_loading", "strain_reached"})
      if (s.contains(key) && s[key].is_number()) res.inform(id + ": " + key, s[key].get<double>());
  }
  res.record(prefix + "runs through the preparation into the loading", complete, double(report["runs"].size()),
             "all", complete == int(report["runs"].size()));
  report_findings(res, report["findings"], prefix + "finding ");
}

TEST(SandStudy, CoarseSevenRunsAndTheFindings) {
  auto& res = Results::of("sand_production_study");
  ASSERT_NE(std::getenv("LBDEM_BINARY"), nullptr) << "LBDEM_BINARY not set (ctest sets it)";
  const std::string out = Results::results_dir() + "/sand_production_study/coarse";
  const int rc = study("--resolution coarse --dt div32 --collision mrt --force-averaging 2 --jobs 2 --seeds 3", out);
  res.inform("study.py exit status (0: every run reached the strain)", rc);
  const auto report = lbdem::verify::read_json(out + "/findings.json");
  report_study(res, report, "");
  // The statistical findings over the seed ensemble (seeds.py: three jittered samples, each run at
  // every strength and flow rate through ci/ensemble.py).
  if (report.contains("seed_findings")) report_findings(res, report["seed_findings"], "seed finding ");
  res.record("seed ensemble evaluated", report.contains("seed_findings") ? 1 : 0, 1, "all",
             report.contains("seed_findings"));
  res.inform(
      "study wall time (2 jobs)", report["wall_time_s"].get<double>(), "s",
      "load average before " + report["load_before"].dump() + ", after " + report["load_after"].dump());
}

// Issue 10 item 5 and verification 6: the medium (32 δx per grain, δt/16 with MRT) and the
// paper's resolution (64.5, δt/6.4 with BGK, the two cores on one run) in the slow tier, the three
// strengths at 2.86 Pa/m; then compare.py puts them beside the coarse study (the case above, run
// first) and says whether the resolutions agree on findings 1-4. Reported, as the findings are:
// at δt/6.4 the full resolution's bursts exceed Mach 0.1 (0.21-0.42, study_full.md), and δt ≤ 6e-6 s
// would hold them at about an hour a run (estimated).
TEST(SandStudy, MediumAndFullResolutionsAgainstTheCoarse) {
  auto& res = Results::of("sand_production_resolutions");
  ASSERT_NE(std::getenv("LBDEM_BINARY"), nullptr) << "LBDEM_BINARY not set (ctest sets it)";
  const std::string dir = Results::results_dir() + "/sand_production_resolutions";
  const std::string three = "R0p0078N_dp2p86_", four = "R0p039N_dp2p86_", five = "R0p078N_dp2p86_";
  const int rc_medium =
      study("--resolution medium --dt div16 --collision mrt --jobs 2 --runs " + three + "div16," + four + "div16," +
                five + "div16",
            dir + "/medium");
  const int rc_full = study("--resolution full --dt small --collision bgk --jobs 1 --threads 2 --monitor-interval 1e-3 "
                            "--runs " + three + "small," + four + "small," + five + "small",
                            dir + "/full");
  res.inform("study.py exit status, medium", rc_medium);
  res.inform("study.py exit status, full", rc_full);
  report_study(res, lbdem::verify::read_json(dir + "/medium/findings.json"), "medium: ");
  report_study(res, lbdem::verify::read_json(dir + "/full/findings.json"), "full: ");
  const std::string cmp = "/usr/bin/python3 " + std::string(LBDEM_SOURCE_DIR) +
                          "/verification/sand_production/compare.py --out '" + dir + "' coarse='" +
                          Results::results_dir() + "/sand_production_study/coarse' medium='" + dir +
                          "/medium' full='" + dir + "/full' > '" + dir + "/compare.log' 2>&1";
  const int rc = std::system(cmp.c_str());
  res.inform("compare.py exit status (2: a study missing, e.g. the coarse one not run)", rc);
  const auto cmpj = lbdem::verify::read_json(dir + "/resolutions.json");
  for (const auto& [name, agree] : cmpj["agree"].items())
    res.inform("resolutions agree on finding " + name + ": 1 yes, 0 no, nan not evaluated",
               agree.is_boolean() ? (agree.get<bool>() ? 1.0 : 0.0) : NAN);
}

}  // namespace
