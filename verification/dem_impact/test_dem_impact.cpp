// Requirement (issue 12, what fails 4): `lbdem check` and `lbdem run` agree on overlaps. With
// Table 1's soft kn a collapsing column overlaps by far more than the old fixed bound of 0.2 r
// and was stopped with exit 3; check now estimates the largest overlap (impact energy against
// kn, the weight above, the servo stress: scene/overlaps.hpp), says so, and the run's bound
// follows from the estimate unless the scene gives max_overlap_ratio.
//  1. A single undamped disc dropped on a floor: the simulated largest overlap equals the exact
//     one of a mass on a linear spring, δ = δs + √(δs² + v² m/k) with δs = m g/k, and the
//     estimate equals it too (it is that formula with the scene's drop, mass and stiffness).
//  2. The 200-disc column (verification/dem_impact/scenes/column_collapse.json): the run ends
//     without a numerical failure, and its largest overlap, measured every step, lies below the
//     estimate and within the stated factor of it.
//  3. The same column with max_overlap_ratio = 0.2 given: check's notes say the run may stop,
//     and the run does stop with a NumericalError (exit 3) — the two agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/dem_system.hpp"
#include "lbdem/scene/derived.hpp"
#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/simulation.hpp"
#include "reference.hpp"
#include "results.hpp"

namespace {

using lbdem::verify::Results;

Results& results() {
  return Results::of("dem_impact");
}

std::string column_path() {
  return std::string(LBDEM_SOURCE_DIR) + "/verification/dem_impact/scenes/column_collapse.json";
}

/// Largest overlap / radius now: disc–disc pairs (the smaller radius) and the scene's fixed
/// walls (they never move in these scenes).
double max_overlap_ratio_now(const lbdem::Simulation& sim) {
  const auto& p = sim.dem()->particles();
  const auto& walls = sim.scene().solids->walls;
  const std::size_t n = p.x.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
      worst = std::max(worst, (p.radius[i] + p.radius[j] - d) / std::min(p.radius[i], p.radius[j]));
    }
    for (const auto& w : walls) {
      const double gap = (p.x[i] - w.point[0]) * w.normal[0] + (p.y[i] - w.point[1]) * w.normal[1];
      worst = std::max(worst, (p.radius[i] - gap) / p.radius[i]);
    }
  }
  return worst;
}

/// Runs to the end; the largest overlap ratio over every step.
double run_and_measure(lbdem::Simulation& sim) {
  double worst = 0.0;
  while (!sim.finished()) {
    sim.step();
    worst = std::max(worst, max_overlap_ratio_now(sim));
  }
  return worst;
}

TEST(DemImpact, SingleDropIsBelowTheEstimate) {
  // r = 1 mm, t = 1 m, ρs = 2650, kn = 2.5e4 N/m (Table 1), no damping, dropped from a gap h.
  const double r = 1e-3, h = 0.02, g = 9.81, kn = 2.5e4;
  nlohmann::json mat = {{"density", 2650.0}, {"kn", kn}, {"cn", 0.0}};
  nlohmann::json j = {
      {"schema_version", 1},
      {"name", "single_drop"},
      {"domain", {{"size", {0.01, 0.03}}, {"thickness", 1.0}}},
      {"solids",
       {{"materials", {{"sand", mat}}},
        {"particles", {{{"material", "sand"}, {"position", {0.005, r + h}}, {"radius", r}}}},
        {"walls", {{{"name", "floor"}, {"point", {0.0, 0.0}}, {"normal", {0.0, 1.0}}, {"material", "sand"}}}},
        {"gravity", {0.0, -g}},
        {"dt", 1e-6}}},
      {"stop", {{"time", 0.075}}}};
  const lbdem::Scene scene = lbdem::load_scene_json(j);
  lbdem::Simulation sim(scene);
  const auto& est = sim.derived().overlap;
  // The exact largest overlap: the wall contact is kn in series with itself (= kn), m* = m.
  const double m = 2650.0 * M_PI * r * r;
  const double v = std::sqrt(2.0 * g * h), ds = m * g / kn;
  const double exact = (ds + std::sqrt(ds * ds + v * v * m / kn)) / r;
  const double measured = run_and_measure(sim);
  results().inform("single drop: impact velocity of the estimate", est.impact_velocity, "m/s");
  results().expect_against("single drop: simulated largest overlap / r against the exact one", measured,
                           exact, "single_drop_exact");
  results().expect("single drop: estimate over the exact largest overlap", est.ratio / exact,
                   "estimate_over_exact_single");
  results().expect("single drop: estimate over the exact largest overlap (not above)", est.ratio / exact,
                   "estimate_over_exact_single_max");
}

TEST(DemImpact, ColumnCollapseRunsWithinTheResolvedBound) {
  const lbdem::Scene scene = lbdem::load_scene_file(column_path());
  ASSERT_FALSE(scene.solids->max_overlap_ratio.has_value()) << "the scene must leave the bound to check";
  lbdem::Simulation sim(scene);
  const auto& d = sim.derived();
  results().inform("column: expected largest overlap / r (check)", d.overlap.ratio);
  results().inform("column: impact term / r", d.overlap.impact_ratio);
  results().inform("column: weight term / r", d.overlap.weight_ratio);
  results().inform("column: the run's resolved bound / r", d.overlap_bound);
  double measured = 0.0;
  bool failed = false;
  try {
    measured = run_and_measure(sim);
  } catch (const lbdem::NumericalError& e) {
    failed = true;
    ADD_FAILURE() << "the column stopped although check admitted it: " << e.what();
  }
  EXPECT_FALSE(failed);
  results().record("column: runs to the end within the resolved bound (1 = yes)", failed ? 0.0 : 1.0, 1.0,
                   "exact", !failed);
  results().expect("column: largest overlap / r, simulated (old fixed bound 0.2)", measured,
                   "column_above_old_bound");
  results().expect("column: simulated largest overlap over the estimate", measured / d.overlap.ratio,
                   "column_measured_over_estimate_max");
  results().expect("column: simulated largest overlap over the estimate (not far below)",
                   measured / d.overlap.ratio, "column_measured_over_estimate_min");
}

TEST(DemImpact, GivenTightBoundIsPredictedByCheckAndStopsTheRun) {
  const lbdem::Scene scene = lbdem::load_scene_file(column_path(), {"/solids/max_overlap_ratio=0.2"});
  const lbdem::DerivedParameters d = lbdem::derive(scene);
  const bool noted = std::any_of(d.notes.begin(), d.notes.end(), [](const std::string& s) {
    return s.find("expected overlap exceeds the scene's max_overlap_ratio") != std::string::npos;
  });
  EXPECT_TRUE(noted) << "check must say that the run may stop";
  lbdem::Simulation sim(scene);
  bool stopped = false;
  try {
    run_and_measure(sim);
  } catch (const lbdem::NumericalError&) {
    stopped = true;
  }
  results().record(
      "column with max_overlap_ratio = 0.2: check notes it and the run stops with exit 3 (1 = both)",
      noted && stopped ? 1.0 : 0.0, 1.0, "exact", noted && stopped);
}

}  // namespace
