// Requirement (issue 10, items 1, 2 and 5; paper §4.2): the coarse sand-production scene
// (verification/sand_production/scenes/sand_coarse.json, 16 δx per grain) runs its stated
// preparation and a first piece of loading with `lbdem run`:
//   - the preparation runs in the order: the intact sample's consolidation ends static on
//     the PFC criteria (kinetic/elastic ≤ 1e-4, mean unbalanced / mean contact force ≤ 1e-3)
//     with the servo stresses within 1 % and no bond yet; the bonds go in at its end; the
//     excavation stage deletes the cavity's discs and ends static on the same criteria with the
//     bonds (almost) intact;
//   - the flow spin-up (grains held) ends with the mass flux settled within 1 % over its window,
//     recomputed here from the monitor column fluid_flux_x_kg_m2_s;
//   - the fluid Mach number stays below 0.1 over the whole run; the fluid mass per 1000 steps
//     is conserved to 1e-10 relative where no body moves (the spin-up);
//   - the produced-grain monitors exist and are consistent (count and mass never decrease, mass =
//     count × grain mass), and the breaks per grain agree with the break count (monitors and the
//     particle VTP's broken_bonds field).
// Tolerances and their reasons: reference-data/sand_production/meta.json.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include "process.hpp"
#include "readers.hpp"
#include "reference.hpp"
#include "results.hpp"

namespace {
namespace fs = std::filesystem;
using lbdem::verify::Reference;
using lbdem::verify::Results;

const Reference& ref() {
  return Reference::of("sand_production");
}
Results& results() {
  return Results::of("sand_production");
}

/// The coarse run, once per process: monitors every step, no fluid VTI.
struct CoarseRun {
  std::string out;
  int exit_code = -1;
  std::string output;
  std::map<std::string, std::vector<double>> m;
  nlohmann::json summary, scene;
};

const CoarseRun& coarse_run() {
  static const CoarseRun run = [] {
    CoarseRun r;
    r.out = Results::results_dir() + "/sand_production/coarse";
    fs::remove_all(r.out);
    char strain[32];
    std::snprintf(strain, sizeof strain, "%.6g", ref().value("coarse_strain"));
    const auto c = lbdem::verify::run_lbdem(
        "run '" + lbdem::verify::case_scene("sand_production", "sand_coarse") + "' --out '" + r.out +
        "' --no-progress --threads 2 --set /output/monitor_interval=0 --set /output/fluid=false"
        " --set /output/vtk_interval=0 --set /loading/3/axial_strain=" +
        strain);
    r.exit_code = c.exit_code;
    r.output = c.output;
    if (c.exit_code != 0) return r;
    r.m = lbdem::verify::read_csv_named(r.out + "/monitors.csv");
    r.summary = lbdem::verify::read_json(r.out + "/summary.json");
    r.scene = lbdem::verify::read_json(r.out + "/scene.resolved.json");
    return r;
  }();
  return run;
}

/// First row index whose stage column is at least k (the state at the end of stage k − 1).
std::size_t first_row_of_stage(const CoarseRun& r, double k) {
  const auto& st = r.m.at("stage");
  for (std::size_t i = 0; i < st.size(); ++i)
    if (st[i] >= k) return i;
  return st.size();
}

TEST(SandProduction, CoarsePreparationIsStaticBeforeTheFlow) {
  const auto& r = coarse_run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The last row of each preparation stage (monitors every step): the criteria held over the last
  // settle_time (> one step), so on it too. The first row of the spin-up is after stop_motion
  // (K = 0 by construction) and would prove nothing.
  const double target = ref().value("seating_stress");
  for (int k : {0, 1}) {
    const std::string stage = k == 0 ? "consolidation (intact) end: " : "excavation end: ";
    const std::size_t next = first_row_of_stage(r, k + 1);
    ASSERT_LT(next, r.m.at("stage").size()) << "stage " << k << " never ended";
    ASSERT_GT(next, 0u);
    const std::size_t end = next - 1;
    results().expect(stage + "kinetic / elastic energy", r.m.at("kinetic_over_elastic")[end],
                     "static_kinetic_over_elastic");
    results().expect(stage + "mean unbalanced / mean contact force", r.m.at("unbalanced_ratio")[end],
                     "static_unbalanced_ratio");
    results().expect_against(stage + "sigma_yy", r.m.at("sigma_yy_Pa")[end], target, "consolidation_stress",
                             "Pa");
    results().inform("preparation: " + stage + "LBM steps (fluid frozen)", r.m.at("step")[end], "steps");
    results().inform("preparation: " + stage + "simulated time", r.m.at("time_s")[end], "s");
  }
  // The order: no bond during the consolidation, the bonds in at its end (the first row
  // of the excavation stage), and the excavation must not break them (findings.md §1: unbonded,
  // the rim collapses into an open cavity; bonded first, the weak bonds break).
  const std::size_t begin1 = first_row_of_stage(r, 1), end1 = first_row_of_stage(r, 2) - 1;
  results().expect("consolidation: bonds present before the excavation stage", r.m.at("bonds")[begin1 - 1],
                   "no_bonds_before");
  results().inform("bonds installed at the end of the consolidation", r.m.at("bonds")[begin1], "bonds");
  results().expect("consolidation: bonds broken", r.m.at("breaks_total")[end1], "consolidation_breaks");
  const double n = r.summary["dem"]["particles"].get<double>();
  // The intact sample's count: the first particle VTP (written at step 0, before the excavation).
  std::ifstream first(r.out + "/particles_00000000.vtp");
  const std::string head((std::istreambuf_iterator<char>(first)), std::istreambuf_iterator<char>());
  const auto at = head.find("NumberOfPoints=\"");
  ASSERT_NE(at, std::string::npos);
  const double intact = std::stod(head.substr(at + 16));
  results().inform("discs in the intact sample", intact, "discs");
  results().inform("discs excavated (cavity cut after the consolidation)", intact - n, "discs");
}

// The weakest bonds (0.0078 N) through the same preparation: consolidated at the seating stress,
// bonded, excavated and re-equilibrated, the sample must enter the spin-up intact, with no grain
// produced (paper Fig. 10a). At a seating stress of 111 Pa the excavation broke 1,109 of its bonds
// and 15 grains fell into the cavity (findings.md session 13), which this test refuses.
TEST(SandProduction, CoarseWeakestBondsSurviveThePreparation) {
  const std::string out = Results::results_dir() + "/sand_production/coarse_weak_preparation";
  fs::remove_all(out);
  char strength[32], stop[32];
  std::snprintf(strength, sizeof strength, "%.6g", ref().value("weak_strength"));
  std::snprintf(stop, sizeof stop, "%.6g", ref().value("weak_preparation_time"));
  const auto c = lbdem::verify::run_lbdem(
      "run '" + lbdem::verify::case_scene("sand_production", "sand_coarse") + "' --out '" + out +
      "' --no-progress --threads 2 --no-vtk --set /output/monitor_interval=0 --set /output/fluid=false" +
      " --set bonds.normal_strength=" + strength + " --set bonds.shear_strength=" + strength +
      " --set /stop/time=" + stop);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  CoarseRun r;
  r.m = lbdem::verify::read_csv_named(out + "/monitors.csv");
  const std::size_t spin = first_row_of_stage(r, 2);
  ASSERT_LT(spin, r.m.at("stage").size()) << "the excavation stage had not ended at the stop time";
  results().inform("weakest bonds: bonds installed", r.m.at("bonds")[first_row_of_stage(r, 1)], "bonds");
  results().expect("weakest bonds: broken by the preparation", r.m.at("breaks_total")[spin], "consolidation_breaks");
  results().expect("weakest bonds: grains produced by the preparation", r.m.at("produced_grains")[spin],
                   "preparation_produced");
  results().inform("weakest bonds: preparation's simulated time", r.m.at("time_s")[spin], "s");
}

TEST(SandProduction, CoarseSpinUpSettlesTheFlux) {
  const auto& r = coarse_run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::size_t begin1 = first_row_of_stage(r, 2), end1 = first_row_of_stage(r, 3);
  ASSERT_LT(end1, r.m.at("stage").size()) << "the spin-up never ended";
  const auto& t = r.m.at("time_s");
  const auto& q = r.m.at("fluid_flux_x_kg_m2_s");
  const double window = r.scene["loading"][2]["flux_window"].get<double>();
  double worst = 0;
  for (std::size_t i = begin1; i <= end1; ++i)
    if (t[i] >= t[end1] - window - 1e-12) worst = std::max(worst, std::abs(q[i] - q[end1]));
  results().expect("spin-up end: max |q - q_end| / q_end over the flux window", worst / std::abs(q[end1]),
                   "spin_up_flux_settled");
  results().inform("spin-up end: superficial mass flux q", q[end1], "kg/(m² s)");
  results().inform("preparation: spin-up, LBM steps (grains held)",
                   r.m.at("step")[end1] - r.m.at("step")[begin1], "steps");
  results().inform("preparation: spin-up, simulated time", t[end1] - t[begin1], "s");
  // Nothing moves while held: the grains' speed stays 0 and no bond breaks.
  double vmax = 0;
  for (std::size_t i = begin1 + 1; i < end1; ++i) vmax = std::max(vmax, r.m.at("max_particle_speed_m_s")[i]);
  results().expect("spin-up: max grain speed while held", vmax, "held_speed");
  // The fluid mass where no body moves (the held stage, after its first step's remap).
  const auto& mass = r.m.at("fluid_mass_lattice");
  const double steps = r.m.at("step")[end1] - r.m.at("step")[begin1 + 1];
  const double drift = std::abs(mass[end1] - mass[begin1 + 1]) / mass[begin1 + 1] * 1000.0 / steps;
  // meta.json: mass_drift_per_1000 (8.8e-7 while the loading walls bounded the fluid; 0 since they
  // are DEM bodies only).
  results().expect_against("spin-up: fluid mass drift per 1000 steps (relative)", drift, 0.0,
                           "mass_drift_per_1000");
}

// The spin-up samples its flux every flux_sample_interval (default flux_window / 200), not
// every step (a sample is a lattice pass: 30 % of a held step at the full resolution). Against the
// plain path, the same run sampling every step: the sampled end comes within one interval of the
// every-step end, at a flux within the settling tolerance of the every-step end's.
TEST(SandProduction, CoarseSpinUpSampledFluxEndsAsTheEveryStepCheck) {
  const auto& r = coarse_run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::size_t end = first_row_of_stage(r, 3);
  ASSERT_LT(end, r.m.at("stage").size()) << "the spin-up never ended";
  const double dt = r.scene["fluid"]["dt"].get<double>();
  const double h = r.scene["loading"][2]["flux_sample_interval"].get<double>();
  ASSERT_GT(h, 2.0 * dt) << "the default interval must span several steps for the comparison to mean anything";
  const std::string out = Results::results_dir() + "/sand_production/coarse_flux_every_step";
  fs::remove_all(out);
  char every[32], stop[32];
  std::snprintf(every, sizeof every, "%.9g", 0.5 * dt);
  std::snprintf(stop, sizeof stop, "%.9g", r.m.at("time_s")[end] + 2.0 * h);
  const auto c = lbdem::verify::run_lbdem(
      "run '" + lbdem::verify::case_scene("sand_production", "sand_coarse") + "' --out '" + out +
      "' --no-progress --threads 2 --no-vtk --set /output/monitor_interval=0 --set /output/fluid=false" +
      " --set /loading/2/flux_sample_interval=" + every + " --set /stop/time=" + stop);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  CoarseRun e;
  e.m = lbdem::verify::read_csv_named(out + "/monitors.csv");
  const std::size_t end_e = first_row_of_stage(e, 3);
  ASSERT_LT(end_e, e.m.at("stage").size()) << "the every-step spin-up had not ended at the stop time";
  const double delay = (r.m.at("time_s")[end] - e.m.at("time_s")[end_e]) / h;
  results().expect("spin-up end: |sampled - every-step end time|, in sample intervals", std::abs(delay),
                   "spin_up_sampled_delay");
  results().inform("spin-up end: sampled minus every-step end time", delay, "sample intervals");
  const auto& q = r.m.at("fluid_flux_x_kg_m2_s");
  const auto& qe = e.m.at("fluid_flux_x_kg_m2_s");
  results().expect("spin-up end: |q_sampled - q_every_step| / |q_every_step|",
                   std::abs(q[end] - qe[end_e]) / std::abs(qe[end_e]), "spin_up_sampled_flux");
  results().inform("spin-up: flux sample interval", h / dt, "steps");
}

TEST(SandProduction, CoarseRunStaysBelowMachLimit) {
  const auto& r = coarse_run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::size_t begin1 = first_row_of_stage(r, 2), begin2 = first_row_of_stage(r, 3);
  const auto& mach = r.m.at("fluid_max_mach_steps");  // every step's, not the rows' alone
  double all = 0, loading = 0;
  for (std::size_t i = 0; i < mach.size(); ++i) all = std::max(all, mach[i]);
  for (std::size_t i = begin2; i < mach.size(); ++i) loading = std::max(loading, mach[i]);
  results().expect("max fluid Mach over the run", all, "max_mach");
  results().inform("fluid Mach, first coupled step (spin-up)", mach[std::min(begin1 + 1, mach.size() - 1)]);
  results().inform("fluid Mach, first loading step", mach[std::min(begin2 + 1, mach.size() - 1)]);
  results().inform("max fluid Mach during loading", loading);
  double vmax = 0;
  for (std::size_t i = begin2; i < mach.size(); ++i)
    vmax = std::max(vmax, r.m.at("max_particle_speed_m_s")[i]);
  results().inform("max grain speed during loading", vmax, "m/s");
  results().inform("axial strain reached", r.m.at("axial_strain").back());
  // The fluid mass during the loading (bodies move: covered and uncovered nodes), reported.
  const auto& mass = r.m.at("fluid_mass_lattice");
  const double steps = r.m.at("step").back() - r.m.at("step")[begin2];
  if (steps > 0)
    results().inform("loading: fluid mass change per 1000 steps (relative)",
                     std::abs(mass.back() - mass[begin2]) / mass[begin2] * 1000.0 / steps);
  const auto& timers = r.summary["timers"];
  for (const auto& [name, v] : timers.items()) results().inform("timer " + name, v.get<double>(), "s");
  results().inform("wall time (lbdem run, 2 threads)", r.summary["wall_time_s"].get<double>(), "s");
  // issue 10's performance figure: peak memory against the two population lattices' own size
  ASSERT_TRUE(r.summary.contains("memory") && r.summary["memory"].contains("peak_rss_over_populations"));
  const auto& mem = r.summary["memory"];
  EXPECT_GT(mem["populations_bytes"].get<double>(), 0.0);
  EXPECT_GE(mem["peak_rss_bytes"].get<double>(), mem["populations_bytes"].get<double>());
  results().inform("peak resident memory / the populations' own size", mem["peak_rss_over_populations"].get<double>());
  results().inform("steps", r.summary["steps"].get<double>(), "steps");
}

// Issue 10 verification 6, the fluid mass: the monitors' ledger (sim/simulation.hpp) splits each
// step's change of Σρ into what the mapping moved (covered nodes out, refilled nodes in: the
// non-shell scheme changes the fluid's extent by design, SPEC.md §1.4) and what the fluid step
// changed. The ledger must close row by row, and the fluid step must conserve the mass to 1e-10
// relative per 1000 steps, while nothing moves (the held spin-up) and while the grains move (the
// loading): the scenes take ρ0 in eq. (16)'s moving-wall term (coupling.wall_density reference),
// whose terms cancel over each grain's links (coupling/params.hpp, WallDensity).
TEST(SandProduction, CoarseFluidMassLedger) {
  const auto& r = coarse_run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* col : {"fluid_mass_mapped_lattice", "fluid_mass_stepped_lattice"})
    ASSERT_TRUE(r.m.count(col)) << "monitor column " << col << " missing";
  const auto& mass = r.m.at("fluid_mass_lattice");
  const auto& mapped = r.m.at("fluid_mass_mapped_lattice");
  const auto& stepped = r.m.at("fluid_mass_stepped_lattice");
  const auto& step = r.m.at("step");
  double worst = 0;  // rows are every step (the run's monitor_interval 0)
  for (std::size_t i = 1; i < mass.size(); ++i)
    worst = std::max(worst, std::abs(mass[i] - mass[i - 1] - mapped[i] - stepped[i]) / mass[i - 1]);
  results().expect("mass ledger: |M_n - M_n-1 - mapped - stepped| / M, worst row", worst,
                   "mass_ledger_closure");
  // Per 1000 steps over a stage's rows [begin, end): the fluid steps' sum, and what the mapping moved.
  auto per_1000 = [&](std::size_t begin, std::size_t end, const std::vector<double>& col) {
    double sum = 0;
    for (std::size_t i = begin; i < end; ++i) sum += col[i];
    return std::abs(sum) / mass[begin] * 1000.0 / (step[end - 1] - step[begin] + 1);
  };
  // The spin-up's first step re-maps after the frozen stages (its second row): from the row after.
  const std::size_t spin = first_row_of_stage(r, 2) + 2, load = first_row_of_stage(r, 3), end = mass.size();
  ASSERT_LT(spin, load);
  ASSERT_LT(load, end);
  results().expect("spin-up (held): fluid steps' mass change per 1000 steps (relative)",
                   per_1000(spin, load, stepped), "mass_conserved_per_1000");
  results().expect("loading: fluid steps' mass change per 1000 steps (relative)", per_1000(load, end, stepped),
                   "mass_conserved_per_1000");
  results().inform("spin-up (held): mass moved by the mapping per 1000 steps (relative)",
                   per_1000(spin, load, mapped));
  results().inform("loading: mass moved by covers and uncovers per 1000 steps (relative)",
                   per_1000(load, end, mapped));
  results().inform("loading: steps", step[end - 1] - step[load] + 1, "steps");
}

TEST(SandProduction, CoarseProducedGrainsAndBreaksAreConsistent) {
  const auto& r = coarse_run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* col : {"produced_grains", "produced_mass_kg", "breaks_total",
                          "broken_bonds_per_grain_mean", "broken_bonds_per_grain_max"})
    ASSERT_TRUE(r.m.count(col)) << "monitor column " << col << " missing";
  const auto& count = r.m.at("produced_grains");
  const auto& mass = r.m.at("produced_mass_kg");
  const auto& breaks = r.m.at("breaks_total");
  const auto& mean = r.m.at("broken_bonds_per_grain_mean");
  const double grain_mass = 2650.0 * std::numbers::pi * 1e-3 * 1e-3 * 1.0;  // ρs π r² t (SPEC §2)
  const double n = r.summary["dem"]["particles"].get<double>();
  int decreases = 0;
  double worst_mass = 0, worst_mean = 0;
  for (std::size_t i = 0; i < count.size(); ++i) {
    if (i > 0) decreases += (count[i] < count[i - 1]) + (mass[i] < mass[i - 1]) + (breaks[i] < breaks[i - 1]);
    worst_mass = std::max(worst_mass, std::abs(mass[i] - count[i] * grain_mass) / grain_mass);
    worst_mean = std::max(worst_mean, std::abs(mean[i] * n - 2.0 * breaks[i]));
  }
  results().expect("produced grains, mass and breaks: decreases between rows", decreases, "monotone");
  results().expect("produced mass - count x grain mass (in grain masses), worst row", worst_mass,
                   "produced_mass_consistency");
  results().expect("n x mean broken bonds per grain - 2 x breaks, worst row", worst_mean,
                   "breaks_per_grain_consistency");
  const std::string particles = lbdem::verify::last_snapshot(r.out, "particles_");
  ASSERT_FALSE(particles.empty());
  const double vtp = lbdem::verify::sum_vtk_array(particles, "broken_bonds");
  results().expect_against("final VTP: sum of broken_bonds", vtp, 2.0 * breaks.back(),
                           "breaks_per_grain_vtp");
  results().inform("produced grains at the end", count.back(), "grains");
  results().inform("breaks at the end", breaks.back(), "bonds");
}

}  // namespace
