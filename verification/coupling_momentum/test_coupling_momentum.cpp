// The fluid–solid coupling (coupling/coupler.hpp, SPEC.md §1.4, paper eqs. 16–23), checked
// through the same scene loader and Simulation as `lbdem run`:
//  1. the domain's own walls pass through the coupler's link exchange bitwise as without it;
//  2. momentum balance: with a disc moving through a closed box, the change of the fluid's
//     momentum in a step equals minus the momentum exchange (eq. 17) on all bodies plus the
//     Aidun impulses of the covered and uncovered nodes (eqs. 20, 22), to round-off; without
//     the impulses the balance fails by the momentum of the nodes that changed side;
//  3. Stokes drag of a periodic square array of fixed cylinders (body-force driven, the
//     background pressure force of the coupler included) against Sangani & Acrivos (1982),
//     Table 1, at two resolutions.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "coupled_compare.hpp"
#include "lbdem/core/error.hpp"
#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/simulation.hpp"
#include "reference.hpp"
#include "results.hpp"

namespace {

using lbdem::verify::Reference;
using lbdem::verify::Results;
using nlohmann::json;

const Reference& ref() {
  return Reference::of("coupling_momentum");
}
Results& results() {
  return Results::of("coupling_momentum");
}

// Lattice of n × n nodes with δx = 1e-4 m, ν = 1e-6 m²/s; velocities in m/s.
json fluid_box(int n, double tau, const std::string& operator_name, const json& boundaries) {
  json f = {{"density", 1000.0},
            {"viscosity", 1e-6},
            {"dx", 1e-4},
            {"tau", tau},
            {"collision", {{"operator", operator_name}}},
            {"expected_max_velocity", 0.004},
            {"boundaries", boundaries}};
  (void)n;
  return f;
}

json walls_all_round(const json& lid_velocity) {
  return {{"x_min", {{"type", "bounce_back"}}},
          {"x_max", {{"type", "bounce_back"}}},
          {"y_min", {{"type", "bounce_back"}}},
          {"y_max", {{"type", "bounce_back"}, {"velocity", lid_velocity}}}};
}

json material() {
  return {{"density", 2000.0}, {"kn", 10.0}, {"damping_ratio", 0.1}};
}

lbdem::Scene scene_of(const json& j) {
  return lbdem::load_scene_json(j);
}

// ------------------------------------------------------------------------------------------
TEST(CouplingMomentum, HaloWallsThroughTheCouplerAreBitwiseUnchanged) {
  const int n = 24;
  json base = {{"schema_version", 1},
               {"name", "lid"},
               {"domain", {{"size", {n * 1e-4, n * 1e-4}}}},
               {"fluid", fluid_box(n, 0.8, "bgk",
                                   {{"x_min", {{"type", "periodic"}}},
                                    {"x_max", {{"type", "periodic"}}},
                                    {"y_min", {{"type", "bounce_back"}, {"velocity", {-0.002, 0.0}}}},
                                    {"y_max", {{"type", "bounce_back"}, {"velocity", {0.003, 0.0}}}}})},
               {"stop", {{"steps", 10}}}};
  json coupled = base;
  coupled["solids"] = {{"materials", {{"grain", material()}}}, {"substeps", 1}};
  lbdem::Simulation plain(scene_of(base)), through_coupler(scene_of(coupled));
  ASSERT_TRUE(through_coupler.coupled());
  ASSERT_FALSE(plain.coupled());
  for (int s = 0; s < 300; ++s) plain.step(), through_coupler.step();
  double worst = 0.0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (int i = 0; i < 9; ++i)
        worst = std::max(worst, std::abs(plain.fluid()->population(x, y, i) -
                                         through_coupler.fluid()->population(x, y, i)));
  results().expect("domain walls through the coupler's link exchange: max |Δf| after 300 steps", worst,
                   "halo_bitwise");
  EXPECT_EQ(worst, 0.0);
}

// ------------------------------------------------------------------------------------------
struct Balance {
  double worst_residual = 0.0;  // max over steps of |ΔP + ΣF| / (Σ|δF| over links)
  double worst_without_impulse = 0.0;
  long covered = 0, uncovered = 0;
};

Balance momentum_balance(bool aidun, const std::string& scheme) {
  const int n = 48;
  json j = {{"schema_version", 1},
            {"name", "moving_disc"},
            {"domain", {{"size", {n * 1e-4, n * 1e-4}}}},
            {"fluid", fluid_box(n, 0.8, "trt", walls_all_round({0.0, 0.0}))},
            {"solids",
             {{"materials", {{"grain", material()}}},
              {"particles",
               {{{"material", "grain"},
                 {"position", {14.3e-4, 20.7e-4}},
                 {"radius", 7.2e-4},
                 {"velocity", {0.0021, 0.0013}},
                 {"angular_velocity", 3.0},
                 {"fixed", true}}}},
              {"substeps", 1}}},
            {"coupling", {{"scheme", scheme}, {"aidun_correction", aidun}}},
            {"stop", {{"steps", 10}}}};
  lbdem::Simulation sim(scene_of(j));
  sim.coupler()->track_boundary_force(true);
  Balance b;
  for (int s = 0; s < 400; ++s) {
    const auto p0 = sim.fluid()->total_momentum();
    sim.step();
    const auto p1 = sim.fluid()->total_momentum();
    const auto* c = sim.coupler();
    double fx = c->boundary_force()[0], fy = c->boundary_force()[1];
    double scale = std::abs(c->boundary_force()[0]) + std::abs(c->boundary_force()[1]);
    for (std::size_t i = 0; i < c->link_loads().size(); ++i) {
      fx += c->link_loads()[i].fx + c->impulse_loads()[i].fx;
      fy += c->link_loads()[i].fy + c->impulse_loads()[i].fy;
      scale += std::abs(c->link_loads()[i].fx) + std::abs(c->link_loads()[i].fy);
    }
    const double residual = std::hypot(p1[0] - p0[0] + fx, p1[1] - p0[1] + fy) / scale;
    b.worst_residual = std::max(b.worst_residual, residual);
    b.covered += c->covered_last_map();
    b.uncovered += c->uncovered_last_map();
  }
  return b;
}

TEST(CouplingMomentum, ExchangeAndAidunImpulsesConserveMomentum) {
  for (const std::string scheme : {"bounce_back_non_shell", "galilean_invariant"}) {
    const Balance with = momentum_balance(true, scheme);
    results().inform("moving disc (" + scheme + "): nodes covered / uncovered in 400 steps",
                     double(with.covered + with.uncovered));
    EXPECT_GT(with.covered, 10);
    EXPECT_GT(with.uncovered, 10);
    if (scheme == "bounce_back_non_shell") {
      // eq. (17) exchanges exactly the momentum the bounce-back moves; Wen's GIMEM does not
      // (its −u_w(f̃ − f) term is a force model, not the momentum moved), so only eq. 17 is
      // checked for the balance.
      results().expect("moving disc, eq. 17 + eqs. 20/22: max |ΔP + ΣF| / Σ|δF|", with.worst_residual,
                       "balance_residual");
      const Balance without = momentum_balance(false, scheme);
      results().expect("same without the Aidun impulses: max |ΔP + ΣF| / Σ|δF|", without.worst_residual,
                       "balance_without_impulses");
    } else {
      results().inform("moving disc (" + scheme + "): max |ΔP + ΣF| / Σ|δF| (not a conservation law)",
                       with.worst_residual);
    }
  }
}

// ------------------------------------------------------------------------------------------
/// verification/coupling_momentum/scenes/dkt_uhlmann2005.json (τ = 0.51, d = 32 δx, ρs/ρf = 1.5)
/// for `steps` steps: the period-2 mode of the momentum exchange (coupling/coupler.hpp). Returns
/// the largest step-to-step change |F_n − F_{n−1}| of the lateral hydrodynamic force on either
/// particle over the last 50 steps, relative to the particle's buoyant weight, or infinity when
/// the run stopped with a numerical failure first.
double lateral_alternation(int averaging, int steps) {
  const lbdem::Scene sc =
      lbdem::load_scene_file(lbdem::verify::case_scene("coupling_momentum", "dkt_uhlmann2005"),
                             {"coupling.force_averaging=" + std::to_string(averaging)});
  lbdem::Simulation sim(sc);
  const auto& p = sim.dem()->particles();
  const double buoyant_weight = (1500.0 - 1000.0) * std::numbers::pi * p.radius[0] * p.radius[0] * 9.81;
  std::vector<double> last(p.size(), 0.0);
  double worst = 0.0;
  try {
    for (int s = 1; s <= steps; ++s) {
      sim.step();
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (s > steps - 50) worst = std::max(worst, std::abs(p.external_fx[i] - last[i]));
        last[i] = p.external_fx[i];
      }
    }
  } catch (const lbdem::NumericalError&) {
    return INFINITY;
  }
  return worst / buoyant_weight;
}

TEST(CouplingMomentum, TwoStepForceAveragingRemovesThePeriodTwoGrowth) {
  const int steps = int(ref().value("period2_steps"));
  const double plain = lateral_alternation(1, steps), averaged = lateral_alternation(2, steps);
  // The plain run is expected to fail (exit 3 at step 350, Mach above the bound): recorded as
  // a large finite number so that the report shows it.
  results().expect(
      "dkt_uhlmann2005, last-step force: max |ΔF_lateral| per step / buoyant weight (1e9 = run failed)",
      std::isfinite(plain) ? plain : 1e9, "period2_plain");
  results().expect("same with force_averaging = 2", averaged, "period2_averaged");
  EXPECT_GT(plain, ref().tolerance("period2_plain").value);
}

// ------------------------------------------------------------------------------------------
/// A disc falls through a closed n × n box; stage "prepare" freezes the fluid for `frozen` s.
json frozen_then_coupled(int n, double frozen, int steps) {
  return {{"schema_version", 1},
          {"name", "frozen_then_coupled"},
          {"domain", {{"size", {n * 1e-4, n * 1e-4}}}},
          {"fluid", fluid_box(n, 0.8, "trt", walls_all_round({0.0, 0.0}))},
          {"solids",
           {{"materials", {{"grain", material()}}},
            {"particles", {{{"material", "grain"}, {"position", {24e-4, 30e-4}}, {"radius", 6e-4}}}},
            {"gravity", {0.0, -0.05}},
            {"substeps", 1}}},
          {"loading",
           {{{"name", "prepare"}, {"duration", frozen}, {"fluid", "frozen"}}, {{"name", "run"}, {"duration", 1.0}}}},
          {"stop", {{"steps", steps}}}};
}

TEST(CouplingMomentum, FrozenStageRunsTheDemAloneThenRemapsWithoutImpulses) {
  // The frozen stage lasts 100 steps.
  const int n = 48;
  lbdem::Simulation sim(scene_of(frozen_then_coupled(n, 0.1, 400)));
  std::vector<double> before;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) before.push_back(sim.fluid()->population(x, y, 3));
  const double y0 = sim.dem()->particles().y[0];
  while (sim.stage() == 0) sim.step();
  // Frozen: the fluid did not move, the disc fell under gravity − buoyancy alone.
  double changed = 0.0;
  std::size_t k = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      changed = std::max(changed, std::abs(sim.fluid()->population(x, y, 3) - before[k++]));
  const double t = sim.time(), fall = y0 - sim.dem()->particles().y[0];
  const double g_eff = 0.05 * (1.0 - 1000.0 / 2000.0);  // (1 − ρf/ρs) g, buoyancy from the coupler
  EXPECT_EQ(changed, 0.0);
  results().expect_against("frozen stage: disc fall against ½ (1 − ρf/ρs) g t²", fall, 0.5 * g_eff * t * t,
                           "frozen_fall");
  // First coupled step: a re-map without impulses, then the fluid moves.
  sim.step();
  EXPECT_EQ(sim.coupler()->impulse_loads()[0].fx, 0.0);
  EXPECT_EQ(sim.coupler()->impulse_loads()[0].fy, 0.0);
  for (int s = 0; s < 50; ++s) sim.step();
  EXPECT_GT(sim.fluid()->max_speed(), 0.0);
}

// ------------------------------------------------------------------------------------------
// A monitor row reads the fluid once and keeps that pass while the fluid rests (the frozen
// stage's rows), and the mass ledger reuses one phase's mass as the next one's start
// (sim/simulation.cpp). Through a frozen stage, its remap and the coupled steps after it, every
// row must still hold the fluid as it is (bitwise a fresh pass), and the ledger must close.
TEST(CouplingMomentum, MonitorRowsReadTheFluidAsItIs) {
  const json j = frozen_then_coupled(48, 0.02, 300);
  lbdem::Simulation sim(scene_of(j));
  sim.keep_mass_ledger(true);
  const auto& fresh = *std::as_const(sim).fluid();  // const access keeps the row's pass
  auto column = [](const lbdem::MonitorRow& r, const std::string& name) {
    for (std::size_t i = 0; i < r.names.size(); ++i)
      if (r.names[i] == name) return r.values[i];
    ADD_FAILURE() << "no monitor column " << name;
    return 0.0;
  };
  int stale = 0, steps = 0, wrong_split = 0, event_steps = 0;
  bool first_coupled = true;
  double worst_ledger = 0, mass_before = fresh.total_mass();
  while (!sim.finished()) {
    sim.step();
    ++steps;
    const auto row = std::as_const(sim).monitor_row();
    const double mass = column(row, "fluid_mass_lattice");
    const auto j_fresh = fresh.total_momentum();
    stale += mass != fresh.total_mass() || column(row, "fluid_momentum_x_lattice") != j_fresh[0] ||
             column(row, "fluid_momentum_y_lattice") != j_fresh[1] ||
             column(row, "fluid_max_mach") != fresh.max_mach();
    worst_ledger = std::max(worst_ledger, std::abs(mass - mass_before - column(row, "fluid_mass_mapped_lattice") -
                                                   column(row, "fluid_mass_stepped_lattice")) / mass);
    mass_before = mass;
    // The split: a map that covered or uncovered nodes moved mass, one that changed nothing none
    // (from the second coupled step: the first re-maps afresh and counts its whole marking).
    if (sim.stage() > 0 && !std::exchange(first_coupled, false)) {
      const auto* c = sim.coupler();
      const bool events = c->covered_last_map() + c->uncovered_last_map() > 0;
      const double mapped = column(row, "fluid_mass_mapped_lattice");
      wrong_split += events ? mapped == 0.0 : (c->changed_last_map() == 0 && mapped != 0.0);
      event_steps += events;
    }
  }
  EXPECT_GT(steps, 250);
  EXPECT_GT(event_steps, 10);
  EXPECT_GT(fresh.max_speed(), 0.0);
  EXPECT_EQ(stale, 0) << "rows that did not hold the fluid as it was";
  EXPECT_EQ(wrong_split, 0) << "steps whose mapped mass does not follow the map's events";
  results().expect("monitor rows: mass ledger |M_n - M_n-1 - mapped - stepped| / M, worst row", worst_ledger,
                   "rows_ledger_closure");
  // Rows every 10 steps: fluid_max_mach_steps holds the largest Mach of the steps between them.
  lbdem::Simulation sparse(scene_of(j));
  const auto& sf = *std::as_const(sparse).fluid();
  double worst_max = 0, between = 0;
  int rows = 0;
  for (int s = 1; s <= 250; ++s) {
    sparse.step();
    between = std::max(between, sf.max_mach());
    if (s % 10 != 0) continue;
    const auto row = std::as_const(sparse).monitor_row();
    sparse.row_written();
    const double steps_max = column(row, "fluid_max_mach_steps");
    worst_max = std::max(worst_max, std::abs(steps_max - between) / std::max(between, 1e-300));
    EXPECT_GE(steps_max, column(row, "fluid_max_mach"));
    between = 0;
    ++rows;
  }
  EXPECT_EQ(rows, 25);
  results().expect("rows every 10 steps: |fluid_max_mach_steps - max of max_mach() between| / max, worst row",
                   worst_max, "rows_max_mach_steps");
}

// ------------------------------------------------------------------------------------------
TEST(CouplingMomentum, RemapAfterAFrozenStageRefillsFarNodesFromTheFluid) {
  // A prescribed disc (U, ω) moves 3 radii while the fluid is frozen; the remap of the first
  // coupled step uncovers nodes up to 4 radii from its centre. Refilled with U + ω × (x − R)
  // extrapolated there they would be at Mach ≈ 4× the disc's own speed; the far-uncover refill
  // (coupling/mapping.hpp) keeps the fluid at the disc's bound |U| + |ω| (r_h + √2 δx).
  const int n = 96;
  const double dx = 1e-4, radius = 6e-4, u = 0.004, omega = u / radius;
  const double duration = 3.0 * radius / u;  // 0.45 s = 450 steps of δt = 1e-3 s
  json j = {{"schema_version", 1},
            {"name", "frozen_then_remap"},
            {"domain", {{"size", {n * dx, n * dx}}}},
            {"fluid", fluid_box(n, 0.8, "trt", walls_all_round({0.0, 0.0}))},
            {"solids",
             {{"materials", {{"grain", material()}}},
              {"particles",
               {{{"material", "grain"},
                 {"position", {30e-4, 48e-4}},
                 {"radius", radius},
                 {"velocity", {u, 0.0}},
                 {"angular_velocity", omega},
                 {"fixed", true}}}},
              {"substeps", 1}}},
            {"loading",
             {{{"name", "prepare"}, {"duration", duration}, {"fluid", "frozen"}},
              {{"name", "run"}, {"duration", 1.0}}}},
            {"stop", {{"steps", 1000}}}};
  lbdem::Simulation sim(scene_of(j));
  while (sim.stage() == 0) sim.step();
  const double dt = (0.8 - 0.5) * dx * dx / (3.0 * 1e-6);  // τ = ½ + 3νδt/δx² (eq. 2)
  const double lattice = dt / dx;                          // m/s → lattice velocity
  const double bound = (u + omega * (radius + std::sqrt(2.0) * dx)) * lattice * std::sqrt(3.0);
  double worst = 0.0;
  long far = 0;
  for (int s = 0; s < 5; ++s) {
    sim.step();
    far += sim.coupler()->uncovered_far_last_map();
    worst = std::max(worst, sim.fluid()->max_mach());
  }
  results().inform("frozen 3 radii then coupled: far uncovers refilled from the fluid", double(far));
  results().expect(
      "first 5 coupled steps: max fluid Mach / the disc's bound (|U| + |ω|(r_h + √2 δx)) √3 δt/δx",
      worst / bound, "frozen_remap_mach_ratio");
  EXPECT_GT(far, 100);
}

// ------------------------------------------------------------------------------------------
struct ArrayRun {
  double k, k_ref, solid_fraction_nodes;
  long steps;
};

/// Periodic square cell of n × n nodes with one fixed cylinder of solid fraction c in the
/// middle, driven by a body force along x (TRT, Λ = 3/16). K = F/(μU): F the force per unit
/// length on the cylinder (momentum exchange + background pressure force), U the mean velocity
/// over the whole cell (superficial), as in Sangani & Acrivos (1982).
ArrayRun periodic_array(int n, double c, double k_ref) {
  const double dx = 1e-4, length = n * dx;
  const double radius = length * std::sqrt(c / std::numbers::pi);
  const double nu = 1e-6, tau = 1.0;
  const double dt = (tau - 0.5) * dx * dx / (3 * nu);
  // Body acceleration giving U ≈ 1e-4 δx/δt (Re = 2aU/ν ≈ 1e-2): g L² = K ν U.
  const double u_target = 1e-4 * dx / dt;
  const double g = k_ref * nu * u_target / (length * length);
  json periodic = {{"type", "periodic"}};
  json j = {{"schema_version", 1},
            {"name", "cylinder_array"},
            {"domain", {{"size", {length, length}}}},
            {"fluid",
             {{"density", 1000.0},
              {"viscosity", nu},
              {"dx", dx},
              {"tau", tau},
              {"collision", {{"operator", "trt"}}},
              {"body_acceleration", {g, 0.0}},
              {"expected_max_velocity", 10 * u_target},
              {"boundaries",
               {{"x_min", periodic}, {"x_max", periodic}, {"y_min", periodic}, {"y_max", periodic}}}}},
            {"solids",
             {{"materials", {{"grain", material()}}},
              {"particles",
               {{{"material", "grain"},
                 {"position", {0.5 * length, 0.5 * length}},
                 {"radius", radius},
                 {"fixed", true}}}},
              {"substeps", 1}}},
            {"stop", {{"steps", 10}}}};
  lbdem::Simulation sim(scene_of(j));
  const double nu_lat = (tau - 0.5) / 3.0;
  ArrayRun r{};
  r.k_ref = k_ref;
  double last = 0.0;
  const long max_steps = long(ref().value("max_diffusive_times") * n * n / nu_lat);
  for (long s = 1; s <= max_steps; ++s) {
    sim.step();
    if (s % 200 != 0) continue;
    std::vector<double> rho, ux, uy;
    sim.fluid()->fields(rho, ux, uy);
    double sum = 0.0;
    std::size_t solid = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        if (sim.fluid()->is_solid(x, y)) {
          ++solid;
          continue;
        }
        sum += ux[std::size_t(x + n * y)];
      }
    const double u = sum / double(n * n);
    const auto* cp = sim.coupler();
    const double force = cp->link_loads()[0].fx + cp->background_loads()[0].fx;
    r.k = force / (nu_lat * u);
    r.steps = s;
    r.solid_fraction_nodes = double(solid) / double(n * n);
    if (std::abs(r.k - last) < ref().value("steady_tolerance") * std::abs(r.k)) break;
    last = r.k;
  }
  return r;
}

TEST(CouplingMomentum, PeriodicCylinderArrayMatchesSanganiAcrivos) {
  const std::vector<double> fractions = {0.1, 0.2, 0.3};
  const std::vector<double> k_table = {ref().value("k_c010"), ref().value("k_c020"), ref().value("k_c030")};
  std::vector<double> cells, cs, ks, errors;
  for (std::size_t f = 0; f < fractions.size(); ++f) {
    double previous_error = INFINITY;
    for (const int n : {32, 64}) {
      const ArrayRun r = periodic_array(n, fractions[f], k_table[f]);
      const double error = std::abs(r.k - r.k_ref) / r.k_ref;
      cells.push_back(n), cs.push_back(fractions[f]), ks.push_back(r.k), errors.push_back(error);
      const std::string label = "K = F/(μU), c = " + std::to_string(fractions[f]).substr(0, 4) + ", cell " +
                                std::to_string(n) + " nodes (radius " +
                                std::to_string(n * std::sqrt(fractions[f] / std::numbers::pi)).substr(0, 4) +
                                ")";
      if (n == 64) {
        results().expect_against(label, r.k, r.k_ref, "drag_fine");
        EXPECT_LT(error, previous_error) << "the error must fall with resolution";
      } else {
        results().compare(label, r.k, r.k_ref, "drag_fine");
      }
      previous_error = error;
    }
  }
  results().series("cylinder_array", {"cells", "solid_fraction", "k", "relative_error"},
                   {cells, cs, ks, errors});
}

}  // namespace

// ------------------------------------------------------------------------------------------
// The incremental map (coupling/mapping_band.cpp, lattice/geometry_update.cpp) against the
// plain reference (every body marked again, runs and links from the whole lattice): a packing
// of free discs, thrown and spinning, falling onto a DEM wall that bounds the fluid, covering
// and uncovering nodes every step. Owners, links, loads and populations must agree bit for bit.
// With ladd_shell the discs' nodes stay fluid and change zone (their shell links both ways), the
// floor's nodes stay solid: the zones go through the same incremental update.
namespace {
void incremental_against_full(const std::string& scheme, const std::string& precision = "double") {
  const int n = 64;
  json particles = json::array();
  const double pos[6][2] = {{14.3e-4, 40.7e-4}, {30.1e-4, 44.2e-4}, {47.6e-4, 39.9e-4},
                            {20.2e-4, 22.5e-4}, {38.8e-4, 25.1e-4}, {52.0e-4, 54.5e-4}};
  for (int i = 0; i < 6; ++i)
    particles.push_back({{"material", "grain"},
                         {"position", {pos[i][0], pos[i][1]}},
                         {"radius", (5.5 + 0.5 * i) * 1e-4},
                         {"velocity", {0.002 * ((i % 3) - 1), i % 2 ? 0.001 : -0.001}},
                         {"angular_velocity", 4.0 * (i % 2 ? 1.0 : -1.0)}});
  // One more disc sliding down beside the domain's x_max side: it covers and uncovers the
  // edge column, whose domain-wall links the incremental update then merges again.
  particles.push_back({{"material", "grain"},
                       {"position", {61.0e-4, 40.0e-4}},
                       {"radius", 2.8e-4},
                       {"velocity", {0.0, -0.002}},
                       {"angular_velocity", 1.0}});
  json j = {
      {"schema_version", 1},
      {"name", "packing"},
      {"domain", {{"size", {n * 1e-4, n * 1e-4}}}},
      {"fluid", fluid_box(n, 0.8, "trt", walls_all_round({0.0, 0.0}))},
      {"solids",
       {{"materials", {{"grain", material()}}},
        {"gravity", {0.0, -0.01}},
        {"particles", particles},
        {"walls",
         {{{"name", "floor"}, {"point", {0.0, 6.3e-4}}, {"normal", {0.0, 1.0}}, {"material", "grain"}}}},
        {"substeps", 2}}},
      {"coupling", {{"scheme", scheme}, {"aidun_correction", true}}},
      {"stop", {{"steps", 10}}}};
  j["fluid"]["precision"] = precision;
  lbdem::Simulation fast(scene_of(j)), plain(scene_of(j));
  plain.coupler()->use_reference_mapping();
  for (auto* sim : {&fast, &plain}) sim->coupler()->track_boundary_force(true);
  long events = 0;
  bool same = true;
  std::size_t fewest_wall_links = ~std::size_t(0), most_wall_links = 0;
  for (int s = 0; s < 150 && same; ++s) {
    fast.step(), plain.step();
    const auto* a = fast.coupler();
    events += a->covered_last_map() + a->uncovered_last_map();
    fewest_wall_links = std::min(fewest_wall_links, fast.fluid()->wall_links().size());
    most_wall_links = std::max(most_wall_links, fast.fluid()->wall_links().size());
    same = lbdem::verify::same_coupled_state(fast, plain);
    EXPECT_TRUE(same) << "step " << s;
  }
  const auto& pa = fast.dem()->particles();
  const auto& pb = plain.dem()->particles();
  for (std::size_t i = 0; i < pa.x.size(); ++i) EXPECT_EQ(pa.x[i], pb.x[i]) << i;
  EXPECT_GT(events, 1000);  // the packing covers and uncovers nodes throughout
  // (With ladd_shell the edge nodes stay fluid, only their zone changes: the walls' links stay.)
  if (scheme != "ladd_shell") {
    EXPECT_LT(fewest_wall_links, most_wall_links)
        << "no node next to the side changed: the walls' merge is untested";
  }
  const std::string which = std::string(scheme == "ladd_shell" ? " (ladd_shell: zone changes)" : "") +
                            (precision == "double" ? "" : " (" + precision + ")");
  results().inform(
      "incremental map against the full rebuild" + which + ": nodes covered + uncovered in 150 steps",
      double(events));
}
}  // namespace

TEST(CouplingMomentum, IncrementalMapIsBitwiseTheFullRebuild) {
  incremental_against_full("bounce_back_non_shell");
}
// The fused link exchange in float storage (coupler_links.cpp, fused_row<S, float>) against the
// batch form's in-kernel exchange of the reference path.
TEST(CouplingMomentum, IncrementalMapIsBitwiseTheFullRebuildInFloat) {
  incremental_against_full("bounce_back_non_shell", "float");
}
TEST(CouplingMomentum, IncrementalZonesOfLaddShellAreBitwiseTheFullRebuild) {
  incremental_against_full("ladd_shell");
}

// ------------------------------------------------------------------------------------------
// collect over the owners map() kept (coupler.cpp, collect_by_owner), with map's parallel
// loop on two threads, against the serial collect of the reference path (each link's owner
// looked up again): 196 thrown, spinning discs of 12 δx between a floor and a side wall of the
// DEM, enough links (> 16384) for the parallel loop to run. Loads, domain-wall force, links and
// populations bit for bit (coupled_compare.hpp).
TEST(CouplingMomentum, CollectByKeptOwnersOnTwoThreadsIsBitwiseTheSerialSum) {
  const int n = 224, d = 12, per_side = 14;
  json particles = json::array();
  for (int k = 0; k < per_side * per_side; ++k)
    particles.push_back(
        {{"material", "grain"},
         {"position", {(10.0 + 15.0 * (k % per_side)) * 1e-4, (10.0 + 15.0 * (k / per_side)) * 1e-4}},
         {"radius", 0.5 * d * 1e-4},
         {"velocity", {0.0015 * std::sin(1.3 * k), 0.0015 * std::cos(0.7 * k)}},
         {"angular_velocity", 2.0 * std::sin(2.1 * k)}});
  json j = {{"schema_version", 1},
            {"name", "packing"},
            {"domain", {{"size", {n * 1e-4, n * 1e-4}}}},
            {"fluid", fluid_box(n, 0.8, "bgk", walls_all_round({0.0, 0.0}))},
            {"solids",
             {{"materials", {{"grain", material()}}},
              {"particles", particles},
              {"walls",
               {{{"name", "floor"}, {"point", {0.0, 2.5e-4}}, {"normal", {0.0, 1.0}}, {"material", "grain"}},
                {{"name", "side"}, {"point", {2.5e-4, 0.0}}, {"normal", {1.0, 0.0}}, {"material", "grain"}}}},
              {"substeps", 1}}},
            {"coupling", {{"aidun_correction", true}}},
            {"stop", {{"steps", 10}}}};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  lbdem::Simulation fast(scene_of(j)), plain(scene_of(j));
  plain.coupler()->use_reference_mapping();
  for (auto* sim : {&fast, &plain}) sim->coupler()->track_boundary_force(true);
  bool same = true;
  for (int s = 0; s < 8 && same; ++s) {
    fast.step(), plain.step();
    same = lbdem::verify::same_coupled_state(fast, plain);
    EXPECT_TRUE(same) << "step " << s;
  }
  EXPECT_GT(fast.fluid()->boundary_links().size(), 16384u);
  EXPECT_NE(fast.coupler()->boundary_force()[0], 0.0);  // the domain walls' links were summed
  omp_set_num_threads(threads);
}
