// The coupling's stability map (issue 9 Verification 7 and item 5): a settling disc, the shipped
// scenes/settling_feng1994.json at d = 10 δx in a channel of W = 4d and 12 d long, over
// ρs/ρf ∈ {1.001, 1.01, 1.1, 2, 5, 10} and τ ∈ {0.51, 0.55, 0.6, 0.8, 1.0, 1.5}, with the force
// averaging off (1 step) and on (2 steps), per coupling scheme. Released at rest a quarter of
// the width from a wall, 2 d below the top, it falls, migrates and lands on the bottom wall.
//
// The physical scene cannot be kept across the map (at ρs/ρf = 10 it would settle at Re ≈ 300
// and Mach ≫ 1 on this lattice), so each run keeps the groups that govern the coupling's
// stability instead: τ, ρs/ρf, d/δx and the lattice speed. The gravity is set per run so that
// Faxén's Stokes bound on the terminal velocity (reference-data/settling/meta.json: U_S =
// (ρs/ρf − 1) g d² Λ/(16ν), Λ = 0.5721 at d/W = 1/4) is `lattice_speed` δx/δt: no steady fall is
// faster, so the run stays below Mach 0.02 unless it is unstable. A run is stable when it
// reaches `steps` LBM steps with no numerical failure (exit 3 in `lbdem run`: a non-finite or
// out-of-bound population, density, velocity or Mach, or discs overlapping a wall beyond their
// radius).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/coupling/stability_map.hpp"
#include "lbdem/scene/enum_names.hpp"
#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/simulation.hpp"
#include "readers.hpp"
#include "reference.hpp"
#include "results.hpp"
#include "schemes.hpp"

namespace {

using lbdem::verify::Reference;
using lbdem::verify::Results;
using nlohmann::json;

const Reference& ref() {
  return Reference::of("coupling_stability");
}
Results& results() {
  return Results::of("coupling_stability");
}


struct Outcome {
  bool stable = false;
  long steps = 0;          // LBM steps run
  double landed_gap = -1;  // gap to the bottom wall at the end or at the failure [δx]
  double max_speed = 0;    // largest disc speed [δx/δt]
  std::string failure;
};

Outcome run(const std::string& scheme, double ratio, double tau, int averaging, long steps) {
  json j = lbdem::verify::read_json(std::string(LBDEM_SOURCE_DIR) + "/scenes/settling_feng1994.json");
  const double d = 2.0 * j["solids"]["generators"][0]["radius"].get<double>();
  const double width = j["domain"]["size"][1].get<double>();
  const double nu = j["fluid"]["viscosity"].get<double>();
  const int cells = int(ref().value("cells_per_diameter"));
  const double dx = d / cells, dt = (tau - 0.5) * dx * dx / (3.0 * nu);
  const double length = ref().value("length_in_diameters") * d;
  const double u = ref().value("lattice_speed") * dx / dt;
  const double k = d / width, k2 = k * k;  // Faxén's Λ(d/W), reference-data/settling/meta.json
  const double lambda = std::log(1.0 / k) - 0.9157 + 1.7244 * k2 - 1.7302 * k2 * k2 + 2.4056 * k2 * k2 * k2 -
                        4.5913 * k2 * k2 * k2 * k2;
  const double g = u * 16.0 * nu / ((ratio - 1.0) * d * d * lambda);
  j["fluid"]["dx"] = dx;
  j["fluid"]["tau"] = tau;
  j["fluid"]["expected_max_velocity"] = u;
  j["domain"]["size"][0] = length;
  for (auto& w : j["solids"]["walls"])
    if (w["name"] == "bottom") w["point"][0] = length;
  j["solids"]["generators"][0]["position"][0] = 2.0 * d;
  j["solids"]["materials"]["particle"]["density"] = ratio * j["fluid"]["density"].get<double>();
  j["solids"]["gravity"] = {g, 0.0};
  j["solids"].erase("substeps");  // derived from the DEM critical step, which depends on ρs
  // The map is what check refuses by: measuring it must run the cells it refuses.
  j["coupling"] = {{"scheme", scheme}, {"force_averaging", averaging}, {"check_stability_map", false}};
  j["stop"] = {{"steps", steps}};
  Outcome out;
  std::unique_ptr<lbdem::Simulation> sim;
  try {
    sim = std::make_unique<lbdem::Simulation>(lbdem::load_scene_json(j));
  } catch (const lbdem::SceneError& e) {
    out.failure = std::string("refused: ") + e.what();
    return out;
  }
  const auto& p = sim->dem()->particles();
  try {
    while (!sim->finished()) {
      sim->step();
      out.max_speed = std::max(out.max_speed, std::hypot(p.vx[0], p.vy[0]) * dt / dx);
    }
    sim->fluid()->check_health(sim->steps());
    out.stable = true;
  } catch (const lbdem::NumericalError& e) {
    out.failure = e.what();
  }
  // The gap to the bottom wall when the run ended (a failure's last good state).
  out.steps = sim->steps();
  out.landed_gap = (length - p.x[0] - p.radius[0]) / dx;
  return out;
}

}  // namespace

TEST(CouplingStability, Map) {
  const long steps = long(ref().value("steps"));
  // LBDEM_STABILITY_CORNERS=1: a 3 × 3 subset (a quick look at one scheme), not the map.
  const char* corners = std::getenv("LBDEM_STABILITY_CORNERS");
  const bool subset = corners && std::string(corners) == "1";
  const std::vector<double> ratios =
      subset ? std::vector<double>{1.01, 2.0, 10.0} : std::vector<double>{1.001, 1.01, 1.1, 2.0, 5.0, 10.0};
  const std::vector<double> taus =
      subset ? std::vector<double>{0.55, 0.8, 1.5} : std::vector<double>{0.51, 0.55, 0.6, 0.8, 1.0, 1.5};
  for (const auto& scheme : lbdem::verify::schemes_under_test()) {
    std::vector<double> col_ratio, col_tau, col_fa, col_stable, col_gap, col_speed, col_steps;
    for (int fa : {1, 2})
      for (double ratio : ratios)
        for (double tau : taus) {
          const Outcome o = run(scheme, ratio, tau, fa, steps);
          col_ratio.push_back(ratio), col_tau.push_back(tau), col_fa.push_back(fa);
          col_stable.push_back(o.stable ? 1.0 : 0.0), col_gap.push_back(o.landed_gap);
          col_speed.push_back(o.max_speed), col_steps.push_back(double(o.steps));
          std::printf("%s fa=%d ratio=%g tau=%g: %s gap %.3f dx, max speed %.4f%s%s\n", scheme.c_str(), fa,
                      ratio, tau, o.stable ? "stable" : "UNSTABLE", o.landed_gap, o.max_speed,
                      o.failure.empty() ? "" : ": ", o.failure.substr(0, 160).c_str());
          std::fflush(stdout);
        }
    results().series(
        "map_" + scheme,
        {"density_ratio", "tau", "force_averaging", "stable", "final_gap_dx", "max_speed_lattice", "steps"},
        {col_ratio, col_tau, col_fa, col_stable, col_gap, col_speed, col_steps});
    for (int fa : {1, 2}) {
      double n = 0;
      for (std::size_t k = 0; k < col_fa.size(); ++k)
        if (col_fa[k] == fa) n += col_stable[k];
      results().inform("stable runs of " + std::to_string(ratios.size() * taus.size()) + " (" + scheme +
                           ", force_averaging = " + std::to_string(fa) + ")",
                       n);
    }
  }
}

// The compiled map (coupling/stability_map.hpp) is the committed CSVs, point for point, and the
// cell lookup `lbdem check` uses answers as the table says (fast tier).
TEST(CouplingStability, CompiledTableEqualsCsv) {
  std::size_t compared = 0;
  for (const std::string& scheme : lbdem::verify::kAllSchemes) {
    const auto cols = ref().csv_columns("map_" + scheme + ".csv");
    ASSERT_GE(cols.size(), 4u) << scheme;
    std::vector<lbdem::coupling::CouplingStabilityPoint> mine;
    for (const auto& p : lbdem::coupling::coupling_stability_map())
      if (std::string(lbdem::enum_name(p.scheme)) == scheme) mine.push_back(p);
    ASSERT_EQ(mine.size(), cols[0].size()) << scheme;
    for (std::size_t k = 0; k < mine.size(); ++k) {
      EXPECT_EQ(mine[k].density_ratio, cols[0][k]);
      EXPECT_EQ(mine[k].tau, cols[1][k]);
      EXPECT_EQ(mine[k].force_averaging, int(cols[2][k]));
      EXPECT_EQ(mine[k].stable, cols[3][k] == 1.0);
      // A measured point is its own cell of one corner.
      const auto cell = lbdem::coupling::coupling_map_cell(mine[k].scheme, mine[k].force_averaging,
                                                           mine[k].density_ratio, mine[k].tau);
      EXPECT_TRUE(cell.measured);
      EXPECT_EQ(cell.corners, 1);
      EXPECT_EQ(cell.unstable, mine[k].stable ? 0 : 1);
      ++compared;
    }
  }
  EXPECT_GT(compared, 0u);
  EXPECT_EQ(lbdem::coupling::kMapCellsPerDiameter, ref().value("cells_per_diameter"));
  // Outside the measured range the map says nothing.
  EXPECT_FALSE(lbdem::coupling::coupling_map_cell(lbdem::coupling::Scheme::NonShellBounceBack, 2, 100.0, 0.8).measured);
  EXPECT_FALSE(lbdem::coupling::coupling_map_cell(lbdem::coupling::Scheme::NonShellBounceBack, 2, 2.0, 3.0).measured);
  // Between grid points: the four corners.
  EXPECT_EQ(lbdem::coupling::coupling_map_cell(lbdem::coupling::Scheme::NonShellBounceBack, 2, 3.0, 0.7).corners, 4);
}
