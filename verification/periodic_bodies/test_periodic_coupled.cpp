// A disc crossing the periodic side of a coupled channel (coupling/bodies.hpp, mapping*.cpp,
// lattice/geometry.hpp `bodies_across`): its hydrodynamic force is the force of the same run
// shifted by whole cells so that it never crosses (to round-off: no jump when the centre
// crosses), fluid + body momentum balances per step as in verification/coupling_momentum, and
// the incremental map is bitwise the full rebuild while discs straddle the side. Through the
// CLI: the reproduction (a disc driven out of a periodic box stays, its force non-zero)
// and no silent escape through a closed side (exit 3 naming particle, step and position, no
// non-finite value in the outputs).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "coupled_compare.hpp"
#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/simulation.hpp"
#include "process.hpp"
#include "readers.hpp"
#include "results.hpp"

namespace {

using lbdem::verify::Results;
using nlohmann::json;

Results& results() {
  return Results::of("periodic_bodies");
}

// A channel of 40 × 30 nodes (δx = 0.1 mm, τ = 0.8: δt = 1 ms), periodic along x, walls in y.
constexpr int kNx = 40, kNy = 30;
constexpr double kDx = 1e-4;

json channel(const json& particles, const json& gravity = {0.0, 0.0}) {
  json periodic = {{"type", "periodic"}}, wall = {{"type", "bounce_back"}};
  return {{"schema_version", 1},
          {"name", "periodic_channel"},
          {"domain", {{"size", {kNx * kDx, kNy * kDx}}}},
          {"fluid",
           {{"density", 1000.0},
            {"viscosity", 1e-6},
            {"dx", kDx},
            {"tau", 0.8},
            {"collision", {{"operator", "trt"}}},
            {"expected_max_velocity", 0.003},
            {"boundaries", {{"x_min", periodic}, {"x_max", periodic}, {"y_min", wall}, {"y_max", wall}}}}},
          {"solids",
           {{"materials", {{"grain", {{"density", 2000.0}, {"kn", 10.0}, {"damping_ratio", 0.1}}}}},
            {"gravity", gravity},
            {"particles", particles},
            {"substeps", 2}}},
          {"coupling", {{"aidun_correction", true}}},
          {"stop", {{"steps", 10}}}};
}

// A fixed disc (r = 4.13 δx) driven along x at 0.0021 m/s = 0.021 δx per step. Generic values:
// with r = 4 δx at 0.02 δx per step some node lies exactly on the disc's edge at some step, and
// whether it is covered then depends on the last bit of the centre, which differs between
// two frames shifted by whole cells.
json driven_disc(double x) {
  return json::array({{{"material", "grain"},
                       {"position", {x, 15.37e-4}},
                       {"radius", 4.13e-4},
                       {"velocity", {0.0021, 0.0}},
                       {"angular_velocity", 2.0},
                       {"fixed", true}}});
}

// |ΔP_fluid + Σ loads| / Σ|δF| of the last step (coupling_momentum's balance).
double balance_residual(const lbdem::Simulation& sim, const std::array<double, 2>& p0) {
  const auto p1 = sim.fluid()->total_momentum();
  const auto* c = sim.coupler();
  double fx = c->boundary_force()[0], fy = c->boundary_force()[1];
  double scale = std::abs(fx) + std::abs(fy);
  for (std::size_t i = 0; i < c->link_loads().size(); ++i) {
    fx += c->link_loads()[i].fx + c->impulse_loads()[i].fx;
    fy += c->link_loads()[i].fy + c->impulse_loads()[i].fy;
    scale += std::abs(c->link_loads()[i].fx) + std::abs(c->link_loads()[i].fy);
  }
  return std::hypot(p1[0] - p0[0] + fx, p1[1] - p0[1] + fy) / scale;
}

// ------------------------------------------------------------------------------------------
TEST(PeriodicBodies, DiscCrossingTheSideFeelsTheInteriorForce) {
  // Run A starts at x = 31 δx and crosses x = L at step 429; run B starts 20 δx (whole
  // cells) to the left and never crosses. The lattice is uniform along x, so B is A shifted.
  const double shift = 20 * kDx;
  lbdem::Simulation a(lbdem::load_scene_json(channel(driven_disc(31e-4)))),
      b(lbdem::load_scene_json(channel(driven_disc(31e-4 - shift))));
  a.coupler()->track_boundary_force(true);
  const int steps = 700;
  double worst_diff = 0, largest = 0, worst_balance = 0;
  double jump_at_crossing = 0, jump_elsewhere = 0;
  int crossing = -1, straddling = 0;
  double last_fx = NAN;
  for (int s = 1; s <= steps; ++s) {
    const auto p0 = a.fluid()->total_momentum();
    const double x_before = a.dem()->particles().x[0];
    a.step();
    b.step();
    worst_balance = std::max(worst_balance, balance_residual(a, p0));
    const auto& la = a.coupler()->link_loads()[0];
    const auto& lb = b.coupler()->link_loads()[0];
    const double fa = la.fx + a.coupler()->impulse_loads()[0].fx;
    const double fb = lb.fx + b.coupler()->impulse_loads()[0].fx;
    worst_diff =
        std::max({worst_diff, std::abs(fa - fb), std::abs(la.fy - lb.fy), std::abs(la.torque - lb.torque)});
    largest = std::max({largest, std::abs(fb), std::abs(lb.fy)});
    const double x = a.dem()->particles().x[0];
    if (x < x_before) crossing = s;  // wrapped from L to 0
    straddling += a.coupler()->bodies().straddles(a.coupler()->bodies()[0]);
    if (!std::isnan(last_fx)) {
      const double jump = std::abs(fa - last_fx);
      (crossing > 0 && s - crossing <= 2 && s >= crossing)
          ? jump_at_crossing = std::max(jump_at_crossing, jump)
          : jump_elsewhere = std::max(jump_elsewhere, jump);
    }
    last_fx = fa;
    EXPECT_TRUE(x >= 0.0 && x < kNx * kDx) << "step " << s;
  }
  ASSERT_GT(crossing, 0) << "the disc never crossed the periodic side";
  EXPECT_GT(straddling, 100);
  results().inform("driven disc: step at which its centre crosses the periodic side", crossing);
  results().expect("driven disc across the side: max |ΔF| / max |F| against the run that never crosses",
                   worst_diff / largest, "coupled_roundoff");
  results().expect("driven disc: force jump over the crossing / largest step-to-step jump elsewhere",
                   jump_at_crossing / jump_elsewhere, "crossing_jump");
  results().expect("driven disc across the side: momentum balance residual per step (fluid + body)",
                   worst_balance, "balance_residual");
}

// ------------------------------------------------------------------------------------------
namespace {
// The scene transposed (x ↔ y): the channel periodic along y, walls in x.
json transposed(json j) {
  auto swap = [](json& v) { v = json::array({v[1], v[0]}); };
  swap(j["domain"]["size"]);
  json& b = j["fluid"]["boundaries"];
  std::swap(b["x_min"], b["y_min"]);
  std::swap(b["x_max"], b["y_max"]);
  swap(j["solids"]["gravity"]);
  for (json& p : j["solids"]["particles"]) {
    swap(p["position"]);
    if (p.contains("velocity")) swap(p["velocity"]);
  }
  return j;
}

// Three free discs driven by gravity through the periodic side, one of them spinning against a
// fixed disc that straddles the side; covers and uncovers every step. along_y: the transposed
// channel (the owners of the links of the rows on both sides of the y side, Coupler's rows).
void incremental_across(bool along_y) {
  json particles = json::array();
  particles.push_back({{"material", "grain"},
                       {"position", {37e-4, 6e-4}},
                       {"radius", 4.5e-4},
                       {"velocity", {0.0015, 0.0}},
                       {"angular_velocity", 3.0}});
  particles.push_back({{"material", "grain"},
                       {"position", {2e-4, 24e-4}},
                       {"radius", 5e-4},
                       {"velocity", {0.002, 0.0005}},
                       {"angular_velocity", -2.0}});
  particles.push_back({{"material", "grain"},
                       {"position", {30e-4, 15e-4}},
                       {"radius", 3.5e-4},
                       {"velocity", {0.0025, -0.0005}}});
  particles.push_back({{"material", "grain"},
                       {"position", {0.5e-4, 15e-4}},
                       {"radius", 3e-4},
                       {"angular_velocity", 5.0},
                       {"fixed", true}});
  const json j = along_y ? transposed(channel(particles, {0.002, 0.0})) : channel(particles, {0.002, 0.0});
  lbdem::Simulation fast(lbdem::load_scene_json(j)), plain(lbdem::load_scene_json(j));
  plain.coupler()->use_reference_mapping();
  for (auto* sim : {&fast, &plain}) sim->coupler()->track_boundary_force(true);
  long events = 0, straddling = 0;
  bool same = true;
  int s = 0;
  for (; s < 300 && same; ++s) {
    fast.step(), plain.step();
    const auto* a = fast.coupler();
    events += a->covered_last_map() + a->uncovered_last_map();
    for (int k = 0; k < 4; ++k) straddling += a->bodies().straddles(a->bodies()[k]);
    same = lbdem::verify::same_coupled_state(fast, plain);
    EXPECT_TRUE(same) << "step " << s;
  }
  const auto &pa = fast.dem()->particles(), &pb = plain.dem()->particles();
  for (std::size_t i = 0; i < pa.x.size(); ++i) EXPECT_EQ(pa.x[i], pb.x[i]) << i;
  EXPECT_GT(straddling, 300);  // discs straddle the side for hundreds of disc-steps
  EXPECT_GT(events, 200);      // measured 258: the discs cover and uncover nodes throughout
  const std::string side = along_y ? " (y side)" : "";
  results().inform("incremental map across the side" + side + ": disc-steps straddling the side in 300 steps",
                   double(straddling));
  results().inform("incremental map across the side" + side + ": nodes covered + uncovered in 300 steps",
                   double(events));
}
}  // namespace

TEST(PeriodicBodies, IncrementalMapIsBitwiseTheFullRebuildAcrossTheSide) {
  incremental_across(false);
}
TEST(PeriodicBodies, IncrementalMapIsBitwiseTheFullRebuildAcrossTheYSide) {
  incremental_across(true);
}

// ------------------------------------------------------------------------------------------
// Through the CLI, as a user would.
struct CliRun {
  lbdem::verify::CommandResult result;
  std::string dir;
};

CliRun run_scene(const json& j, const std::string& name) {
  const std::string dir = Results::results_dir() + "/periodic_bodies_" + name;
  std::filesystem::create_directories(dir);
  const std::string scene = dir + ".json";
  std::ofstream(scene) << j.dump(1);
  return {lbdem::verify::run_lbdem("run " + scene + " --out " + dir + " --overwrite --no-vtk"), dir};
}

bool has_non_finite(const std::string& file) {
  std::ifstream in(file);
  std::string word;
  std::stringstream all;
  all << in.rdbuf();
  std::string text = all.str();
  for (auto& c : text) c = char(std::tolower(c));
  return text.find("nan") != std::string::npos || text.find("inf") != std::string::npos;
}

TEST(PeriodicBodies, DiscDrivenOutOfAPeriodicBoxStays) {
  // The reproduction: a disc driven out through the x side of a periodic box.
  json j = channel(driven_disc(31e-4));
  j["stop"] = {{"steps", 700}};
  j["output"] = {{"monitor_interval", 0.0}};
  const CliRun r = run_scene(j, "periodic_drive");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.output;
  const json summary = json::parse(std::ifstream(r.dir + "/summary.json"));
  const auto& last = summary.at("final");
  const double x = last.at("p0_x_m").get<double>(), fx = last.at("p0_hydro_fx_N").get<double>();
  EXPECT_TRUE(x >= 0 && x < kNx * kDx) << x;
  EXPECT_LT(x, 31e-4);  // it went across the side and came back in at x = 0
  results().inform("disc driven out of the periodic box: final centre x (m)", x, "m");
  results().inform("disc driven out of the periodic box: final hydrodynamic force x (N)", fx, "N");
  EXPECT_LT(fx, 0.0);  // the fluid still drags it
  EXPECT_FALSE(has_non_finite(r.dir + "/monitors.csv"));
}

TEST(PeriodicBodies, DiscPushedOutOfAClosedBoxEndsWithExit3) {
  // The same disc with the DEM declared closed along x (the fluid stays periodic): its centre
  // leaves the box at step 429, which must stop the run, not hide the disc from the fluid.
  json j = channel(driven_disc(31e-4));
  j["domain"]["periodic_x"] = false;
  j["stop"] = {{"steps", 700}};
  j["output"] = {{"monitor_interval", 0.0}};
  const CliRun r = run_scene(j, "closed_escape");
  EXPECT_EQ(r.result.exit_code, 3) << r.result.output;
  EXPECT_NE(r.result.output.find("particle 0"), std::string::npos) << r.result.output;
  EXPECT_NE(r.result.output.find("at step"), std::string::npos) << r.result.output;
  EXPECT_NE(r.result.output.find("outside the domain"), std::string::npos) << r.result.output;
  EXPECT_FALSE(has_non_finite(r.dir + "/monitors.csv"));
}

}  // namespace
