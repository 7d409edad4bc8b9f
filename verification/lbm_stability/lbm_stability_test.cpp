// Requirement (issue 3 item 7): for BGK, TRT and MRT (its default rates, lattice/params.hpp) the
// largest stable Mach number against τ
// (0.501 … 1.0) in a lid-driven cavity at a fixed resolution, found by bisection with a clear
// stability criterion; the measured map is stored in reference-data/lbm_stability/ and compiled
// into the library (lbm::max_stable_mach), which `lbdem check` uses to refuse scenes outside it.
//
// The stability criterion (meta.json "criterion"): a run of the cavity with lid Mach Ma is
// unstable when within its step budget any fluid node has a non-finite or non-positive density,
// a non-finite velocity, or a speed above twice the lid speed (the cavity's physical maximum is
// the lid speed); it is stable otherwise.
//
// LbmStability.FullMap (slow) re-measures the whole map and compares it with the stored CSV;
// the fast tests check the compiled table against the CSV and a few points of the map.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/collision/collision.hpp"
#include "lbdem/lattice/fluid.hpp"
#include "lbdem/lattice/stability_map.hpp"
#include "lbdem/scene/derived.hpp"
#include "lbdem/scene/scene.hpp"
#include "reference.hpp"
#include "results.hpp"

namespace {

using lbdem::lbm::CollisionOperator;
using lbdem::lbm::BoundaryType;
using lbdem::lbm::Fluid;
using lbdem::lbm::FluidParams;
using lbdem::verify::Reference;
using lbdem::verify::Results;

const Reference& ref() { return Reference::of("lbm_stability"); }

/// Step budget of one run: `lid_passes` times the lid's transit time N/U, within [min, max].
long step_budget(double lid_speed) {
  const double n = ref().value("cavity_size");
  const double steps = ref().value("lid_passes") * n / lid_speed;
  return static_cast<long>(std::clamp(steps, ref().value("min_steps"), ref().value("max_steps")));
}

/// One cavity run; true when it meets the stability criterion above.
bool stable(CollisionOperator op, double tau, double mach) {
  const double cs = 1.0 / std::sqrt(3.0);
  const double lid = mach * cs;
  FluidParams p;
  p.nx = p.ny = static_cast<int>(ref().value("cavity_size"));
  p.tau = tau;
  p.collision = op;
  for (int s = 0; s < 4; ++s) p.boundaries[s].type = BoundaryType::BounceBack;
  p.boundaries[lbdem::kYMax].velocity = {lid, 0.0};
  Fluid fluid(p);
  const long budget = step_budget(lid);
  const long every = static_cast<long>(ref().value("check_interval"));
  try {
    for (long s = 1; s <= budget; ++s) {
      fluid.step();
      if (s % every == 0 || s == budget) fluid.check_health(s, 2.0 * mach);
    }
  } catch (const lbdem::NumericalError&) {
    return false;
  }
  return true;
}

/// Largest stable Mach number: bisection in log Ma between a stable lower and an unstable upper
/// bracket; returns the largest Ma found stable (0 if even the lower bracket is unstable).
double largest_stable_mach(CollisionOperator op, double tau) {
  double lo = ref().value("mach_low"), hi = ref().value("mach_high");
  if (!stable(op, tau, lo)) return 0.0;
  if (stable(op, tau, hi)) return hi;
  const int iterations = static_cast<int>(ref().value("bisections"));
  for (int k = 0; k < iterations; ++k) {
    const double mid = std::sqrt(lo * hi);
    (stable(op, tau, mid) ? lo : hi) = mid;
  }
  return lo;
}

TEST(LbmStability, CompiledTableEqualsCsv) {
  const auto cols = ref().csv_columns("stability_map.csv");
  const auto map = lbdem::lbm::stability_map();
  ASSERT_EQ(cols.size(), 4u);
  ASSERT_EQ(cols[0].size(), map.size());
  for (std::size_t k = 0; k < map.size(); ++k) {
    EXPECT_EQ(cols[0][k], map[k].tau);
    EXPECT_EQ(cols[1][k], map[k].max_mach_bgk);
    EXPECT_EQ(cols[2][k], map[k].max_mach_trt);
    EXPECT_EQ(cols[3][k], map[k].max_mach_mrt);
  }
  EXPECT_EQ(lbdem::lbm::max_stable_mach(CollisionOperator::MRT, map[0].tau), map[0].max_mach_mrt);
  // Interpolation and the out-of-range answer the checker relies on.
  EXPECT_EQ(lbdem::lbm::max_stable_mach(CollisionOperator::BGK, map[0].tau), map[0].max_mach_bgk);
  EXPECT_TRUE(std::isnan(lbdem::lbm::max_stable_mach(CollisionOperator::TRT, 0.5)));
  EXPECT_TRUE(std::isnan(lbdem::lbm::max_stable_mach(CollisionOperator::TRT, map.back().tau + 1.0)));
  const double mid_tau = 0.5 * (map[0].tau + map[1].tau);
  EXPECT_NEAR(lbdem::lbm::max_stable_mach(CollisionOperator::TRT, mid_tau),
              0.5 * (map[0].max_mach_trt + map[1].max_mach_trt), 1e-15);
}

/// `lbdem check`'s use of the map follows the operator: bad scene 39 (BGK at τ = 0.505, a lid at
/// Mach 0.09, above BGK's 0.055) is refused, the same scene with MRT (its map: 0.151) admitted.
/// Bad scene 94 (MRT at τ = 0.501, Mach 0.054, above MRT's 0.041) is refused; with a bulk rate
/// other than the default it is outside what the map covers, so it is admitted (the check's
/// row says so) — only that case tells whether the rates are looked at.
TEST(LbmStability, CheckerUsesTheOperatorsMap) {
  Results& res = Results::of("lbm_stability");
  const std::string dir = std::string(LBDEM_SOURCE_DIR) + "/verification/bad-scenes/scenes/";
  auto refused = [&](const std::vector<std::string>& overrides,
                     const std::string& scene = "39-outside-stability-map.json") {
    const lbdem::Scene sc = lbdem::load_scene_file(dir + scene, overrides);
    try {
      lbdem::check_stability(sc, lbdem::derive(sc));
    } catch (const lbdem::SceneError&) {
      return true;
    }
    return false;
  };
  res.expect("bad scene 39 with BGK refused: 1 = yes", refused({}) ? 1.0 : 0.0, "checker_bgk_refuses");
  res.expect("bad scene 39 with MRT refused: 1 = yes", refused({"fluid.collision.operator=mrt"}) ? 1.0 : 0.0,
             "checker_mrt_admits");
  res.expect("bad scene 39 with MRT at a bulk rate of 1.2 refused: 1 = yes",
             refused({"fluid.collision.operator=mrt", "fluid.collision.bulk_rate=1.2"}) ? 1.0 : 0.0,
             "checker_mrt_admits");
  const std::string mrt_scene = "94-outside-mrt-stability-map.json";
  res.expect("bad scene 94 (MRT, default rates) refused: 1 = yes", refused({}, mrt_scene) ? 1.0 : 0.0,
             "checker_mrt_refuses");
  res.expect("bad scene 94 with a bulk rate of 1.2 refused: 1 = yes",
             refused({"fluid.collision.bulk_rate=1.2"}, mrt_scene) ? 1.0 : 0.0, "checker_mrt_other_rates");
}

/// A few points of the stored map: just below it the cavity is stable, just above unstable.
TEST(LbmStability, FewPointsOfTheMap) {
  Results& res = Results::of("lbm_stability");
  const double margin = ref().value("spot_check_margin");
  for (CollisionOperator op : {CollisionOperator::BGK, CollisionOperator::TRT, CollisionOperator::MRT}) {
    for (double tau : {0.505, 0.55}) {
      const double map_mach = lbdem::lbm::max_stable_mach(op, tau);
      ASSERT_TRUE(std::isfinite(map_mach));
      const std::string tag = std::string(lbdem::lbm::collision_name(op)) + " tau=" + std::to_string(tau).substr(0, 5);
      const bool below = stable(op, tau, map_mach / margin);
      const bool above = stable(op, tau, std::min(map_mach * margin, ref().value("mach_high")));
      res.expect("stable at map Mach / margin, " + tag, below ? 1.0 : 0.0, "stable_below");
      if (map_mach < ref().value("mach_high"))
        res.expect("unstable at map Mach × margin, " + tag, above ? 1.0 : 0.0, "unstable_above");
      res.inform("map: largest stable Mach, " + tag, map_mach);
    }
  }
}

TEST(LbmStability, FullMap) {
  Results& res = Results::of("lbm_stability");
  const auto stored = ref().csv_columns("stability_map.csv");
  std::vector<double> taus, bgk, trt, mrt;
  std::ostringstream csv;
  csv << "# tau, max stable lid Mach BGK, TRT (Lambda = 3/16), MRT (default rates, lattice/params.hpp)\n"
      << "# measured by verification/lbm_stability (LbmStability.FullMap); criterion in meta.json\n"
      << "tau,max_mach_bgk,max_mach_trt,max_mach_mrt\n";
  csv.precision(6);
  for (std::size_t k = 0; k < stored[0].size(); ++k) {
    const double tau = stored[0][k];
    const double m_bgk = largest_stable_mach(CollisionOperator::BGK, tau);
    const double m_trt = largest_stable_mach(CollisionOperator::TRT, tau);
    const double m_mrt = largest_stable_mach(CollisionOperator::MRT, tau);
    taus.push_back(tau);
    bgk.push_back(m_bgk);
    trt.push_back(m_trt);
    mrt.push_back(m_mrt);
    csv << tau << "," << m_bgk << "," << m_trt << "," << m_mrt << "\n";
    const std::string tag = "tau=" + std::to_string(tau).substr(0, 5);
    res.expect_against("BGK largest stable Mach, " + tag, m_bgk, stored[1][k], "map_reproduced");
    res.expect_against("TRT largest stable Mach, " + tag, m_trt, stored[2][k], "map_reproduced");
    if (stored.size() > 3) res.expect_against("MRT largest stable Mach, " + tag, m_mrt, stored[3][k], "map_reproduced");
  }
  res.series("stability_map", {"tau", "max_mach_bgk", "max_mach_trt", "max_mach_mrt"}, {taus, bgk, trt, mrt});
  std::ofstream(Results::results_dir() + "/lbm_stability/stability_map_measured.csv") << csv.str();
}

}  // namespace
