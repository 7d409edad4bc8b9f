// The coupling schemes side by side (coupling/README.md, issue 9 Verification 4–6), through the
// same scene loader and Simulation as `lbdem run`. Per scheme:
//  1. momentum: a prescribed disc moving and spinning in a closed box; the fluid's momentum
//     change per step against the loads on all bodies and the box's walls (exact for psm:
//     coupling/psm/scheme.hpp);
//  2. drag: the Sangani & Acrivos (1982) square array for c = 0.05 … 0.5 (test_square_array.cpp);
//  3. Galilean invariance (Wen et al. 2014): a disc at rest in a uniform stream against a disc
//     moving through fluid at rest at the same relative velocity, and a disc moving with the
//     stream; tabulated;
//  4. a settling disc: no failure, and the noise of its hydrodynamic force (std/mean over a
//     window of the fall) against the non-shell scheme on the same scene.
// LBDEM_COUPLING_SCHEME=<name> (ci/verify.sh --coupling NAME) runs 1–3 for that scheme only.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/simulation.hpp"
#include "lbdem/sim/vtk_snapshots.hpp"
#include "readers.hpp"
#include "reference.hpp"
#include "results.hpp"
#include "schemes.hpp"

namespace {

using lbdem::verify::Reference;
using lbdem::verify::Results;
using nlohmann::json;

const Reference& ref() {
  return Reference::of("coupling_schemes");
}
Results& results() {
  return Results::of("coupling_schemes");
}

json material() {
  return {{"density", 2000.0}, {"kn", 10.0}, {"damping_ratio", 0.1}};
}
json side(const std::string& type) {
  return {{"type", type}};
}
json box(const std::string& type) {
  return {{"x_min", side(type)}, {"x_max", side(type)}, {"y_min", side(type)}, {"y_max", side(type)}};
}
// δx = 1e-4 m, ν = 1e-6 m²/s: δt = (τ − ½) δx²/(3ν).
json fluid(double tau, const std::string& op, const json& boundaries) {
  return {{"density", 1000.0},
          {"viscosity", 1e-6},
          {"dx", 1e-4},
          {"tau", tau},
          {"collision", {{"operator", op}}},
          {"expected_max_velocity", 0.004},
          {"boundaries", boundaries}};
}

/// A disc moving as prescribed (`fixed`: the DEM keeps its velocity), in grain material.
json prescribed_disc(double x, double y, double r, double vx, double vy, double omega = 0.0) {
  return {{"material", "grain"},  {"position", {x, y}},        {"radius", r},
          {"velocity", {vx, vy}}, {"angular_velocity", omega}, {"fixed", true}};
}
/// A box of lx × ly with `fluid` and the prescribed `discs`, coupled by `coupling`.
json disc_scene(const std::string& name, double lx, double ly, const json& fluid, const json& discs,
                const json& coupling) {
  return {{"schema_version", 1},
          {"name", name},
          {"domain", {{"size", {lx, ly}}}},
          {"fluid", fluid},
          {"solids", {{"materials", {{"grain", material()}}}, {"particles", discs}, {"substeps", 1}}},
          {"coupling", coupling},
          {"stop", {{"steps", 10}}}};
}

// ------------------------------------------------------------------------------------------
TEST(CouplingSchemes, MomentumBalancePerScheme) {
  // A DEM wall bounds the fluid at the bottom (a body with bounce-back links in every scheme).
  for (const std::string& scheme : lbdem::verify::schemes_under_test()) {
    const int n = 48;
    json j = {
        {"schema_version", 1},
        {"name", "moving_disc"},
        {"domain", {{"size", {n * 1e-4, n * 1e-4}}}},
        {"fluid", fluid(0.8, "trt", box("bounce_back"))},
        {"solids",
         {{"materials", {{"grain", material()}}},
          {"particles",
           {{{"material", "grain"},
             {"position", {14.3e-4, 20.7e-4}},
             {"radius", 7.2e-4},
             {"velocity", {0.0021, 0.0013}},
             {"angular_velocity", 3.0},
             {"fixed", true}}}},
          {"walls",
           {{{"name", "floor"}, {"point", {0.0, 6.3e-4}}, {"normal", {0.0, 1.0}}, {"material", "grain"}}}},
          {"substeps", 1}}},
        {"coupling", {{"scheme", scheme}}},
        {"stop", {{"steps", 10}}}};
    lbdem::Simulation sim(lbdem::load_scene_json(j));
    sim.coupler()->track_boundary_force(true);
    double worst = 0.0;
    for (int s = 0; s < 400; ++s) {
      const auto p0 = sim.fluid()->total_momentum();
      sim.step();
      const auto p1 = sim.fluid()->total_momentum();
      const auto* c = sim.coupler();
      double fx = c->boundary_force()[0], fy = c->boundary_force()[1];
      double scale = std::abs(fx) + std::abs(fy);
      for (std::size_t i = 0; i < c->link_loads().size(); ++i) {
        fx += c->link_loads()[i].fx + c->impulse_loads()[i].fx;
        fy += c->link_loads()[i].fy + c->impulse_loads()[i].fy;
        scale += std::abs(c->link_loads()[i].fx) + std::abs(c->link_loads()[i].fy);
      }
      worst = std::max(worst, std::hypot(p1[0] - p0[0] + fx, p1[1] - p0[1] + fy) / scale);
    }
    const std::string label =
        "moving disc over a DEM wall (" + scheme + "): max |ΔP_fluid + ΣF_bodies + F_sides| / Σ|F|";
    if (scheme == "psm" || scheme == "bounce_back_non_shell" || scheme == "ladd_shell")
      results().expect(label, worst, "balance_residual");
    else
      results().inform(label + " (not a conservation law)", worst);
  }
}

// ------------------------------------------------------------------------------------------
/// Issue 10 verification 6 per scheme: the fluid mass a step of the fluid changes (the ledger's
/// stepped figure, covers and uncovers counted apart), summed over `steps` steps of a disc moving
/// and spinning through a periodic box whose fluid is driven past it, relative to the fluid mass
/// and per 1000 steps, with eq. (16)'s ρ the local density or ρ0 (coupling.wall_density).
double stepped_mass_per_1000(const std::string& scheme, const std::string& wall_density, int steps) {
  json f = fluid(0.8, "trt", box("periodic"));
  f["body_acceleration"] = {1e-3, 3e-4};  // m/s²: a flow past the disc (1e-5 δx/δt² along x)
  const json j = disc_scene("wall_density", 64e-4, 48e-4, f,
                            json::array({prescribed_disc(20.3e-4, 24.6e-4, 7.2e-4, 0.0021, -0.0013, 3.0)}),
                            {{"scheme", scheme}, {"wall_density", wall_density}});
  lbdem::Simulation sim(lbdem::load_scene_json(j));
  sim.keep_mass_ledger(true);
  const double m0 = sim.fluid()->total_mass();
  double stepped = 0.0;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    stepped += sim.stepped_mass();
  }
  return std::abs(stepped) / m0 * 1000.0 / steps;
}

TEST(CouplingSchemes, WallDensityReferenceConservesTheFluidStepsMass) {
  const int steps = int(ref().value("wall_density_steps"));
  for (const std::string& scheme : lbdem::verify::schemes_under_test()) {
    if (scheme == "psm") continue;  // its discs have no bounce-back links (psm/scheme.hpp)
    const double local = stepped_mass_per_1000(scheme, "local", steps);
    const double reference = stepped_mass_per_1000(scheme, "reference", steps);
    const std::string label = "moving disc in a driven periodic flow (" + scheme +
                              "): |fluid steps' mass change| / M per 1000 steps, wall_density ";
    results().expect(label + "reference", reference, "wall_density_reference_mass");
    results().expect(label + "local", local, "wall_density_local_mass");
  }
}

// ------------------------------------------------------------------------------------------
/// Mean x force on the disc over `steps` steps (lattice units, per unit depth; the load the
/// coupler hands to the DEM without the constant background), a periodic 64 × 48 box, τ = 0.8,
/// disc radius 6.3 δx. `fluid_u`: the fluid's initial velocity, `disc_u`: the disc's prescribed one.
double mean_force(const std::string& scheme, double fluid_u, double disc_u, int steps) {
  json f = fluid(0.8, "trt", box("periodic"));
  f["initial_velocity"] = {fluid_u, 0.0};
  const json j =
      disc_scene("galilean", 64e-4, 48e-4, f,
                 json::array({prescribed_disc(32.2e-4, 24.3e-4, 6.3e-4, disc_u, 0.0)}), {{"scheme", scheme}});
  lbdem::Simulation sim(lbdem::load_scene_json(j));
  double sum = 0.0;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    sum += sim.coupler()->link_loads()[0].fx + sim.coupler()->impulse_loads()[0].fx;
  }
  return sum / steps;
}

TEST(CouplingSchemes, GalileanInvarianceTable) {
  const double u = 0.002;  // m/s = 0.02 δx/δt at δt = 1e-3 s
  const int steps = int(ref().value("galilean_steps"));
  std::vector<double> index, at_rest, moving, with_stream;
  int k = 0;
  for (const std::string& scheme : lbdem::verify::schemes_under_test()) {
    const double a = mean_force(scheme, u, 0.0, steps);   // disc at rest, stream u
    const double b = mean_force(scheme, 0.0, -u, steps);  // fluid at rest, disc −u
    const double c = mean_force(scheme, u, u, steps);     // disc moving with the stream
    results().inform(scheme + ": disc at rest in a stream: mean F_x over " + std::to_string(steps) + " steps",
                     a, "lattice");
    results().inform(scheme + ": |F(disc moving through fluid at rest) − F(at rest in the stream)| / |F|",
                     std::abs(b - a) / std::abs(a));
    results().inform(scheme + ": |F(disc moving with the stream)| / |F(at rest in the stream)|",
                     std::abs(c) / std::abs(a));
    index.push_back(k++), at_rest.push_back(a), moving.push_back(b), with_stream.push_back(c);
  }
  results().series("galilean", {"scheme", "at_rest_in_stream", "moving_through_rest", "moving_with_stream"},
                   {index, at_rest, moving, with_stream});
}

// ------------------------------------------------------------------------------------------
/// Galilean invariance where links are lacking: two discs (r = 8 δx) whose solid nodes touch
/// (gap 0.3 δx, along y and along the diagonal), both moving with a uniform stream of
/// U = 0.05 δx/δt along −y in a periodic box. The continuum gives no force. The mean load on
/// each over 40 steps (two periods of the cover/uncover pattern), relative to ρ0 U² d: the
/// momentum exchange and the lacking links' load (coupling/lacking_links.hpp). The Aidun
/// impulses are left out. They act on the discs only, and they come in events: the window
/// holds one node's ρ0 U more or less, depending on the last bit of the positions (measured
/// 0.031 ρ0 U² d).
TEST(CouplingSchemes, TouchingPairMovingWithTheStream) {
  const double u = 0.005;  // m/s = 0.05 δx/δt at δx = 1e-4 m, δt = 1e-3 s
  const double r = 8e-4, sep = 2.0 * r + 0.3e-4;
  struct Contact {
    const char* name;
    double nx, ny;  // unit vector from the lower disc to the upper one
  };
  for (const std::string& scheme : lbdem::verify::schemes_under_test())
    for (const Contact c :
         {Contact{"vertical", 0.0, 1.0}, Contact{"diagonal", std::sqrt(0.5), std::sqrt(0.5)}}) {
      json f = fluid(0.8, "trt", box("periodic"));
      f["initial_velocity"] = {0.0, -u};
      f["expected_max_velocity"] = u;
      const double x0 = 32.3e-4, y0 = 60.2e-4;  // the upper disc
      const json j = disc_scene("touching_pair", 64e-4, 96e-4, f,
                                {prescribed_disc(x0, y0, r, 0.0, -u),
                                 prescribed_disc(x0 - c.nx * sep, y0 - c.ny * sep, r, 0.0, -u)},
                                {{"scheme", scheme}, {"check_stability_map", false}});
      lbdem::Simulation sim(lbdem::load_scene_json(j));
      const int steps = 40;
      double load[2][3] = {};
      for (int s = 0; s < steps; ++s) {
        sim.step();
        const auto* cp = sim.coupler();
        for (int b = 0; b < 2; ++b) {
          const auto& l = cp->link_loads()[std::size_t(b)];
          const auto e = cp->lacking_link_load(b);
          load[b][0] += (l.fx + e.fx) / steps;
          load[b][1] += (l.fy + e.fy) / steps;
          load[b][2] += (l.torque + e.torque) / steps;
        }
      }
      const double scale = 0.05 * 0.05 * 2.0 * r / 1e-4;  // ρ0 U² d, lattice units
      double force = 0.0, torque = 0.0;
      for (int b = 0; b < 2; ++b) {
        force = std::max(force, std::hypot(load[b][0], load[b][1]) / scale);
        torque = std::max(torque, std::abs(load[b][2]) / (scale * r / 1e-4));
      }
      const std::string label =
          "touching pair moving with the stream (" + scheme + ", " + c.name + " contact): ";
      results().expect(label + "max |mean force| / (rho0 U^2 d)", force, "touching_pair_with_stream");
      results().inform(label + "max |mean torque| / (rho0 U^2 d r)", torque);
    }
}

// ------------------------------------------------------------------------------------------
struct Settling {
  bool finished = false;
  double fall = 0.0;   // δx
  double noise = 0.0;  // std/mean of the vertical hydrodynamic force over the window
  std::vector<double> force;
};

/// A disc (r = 6 δx, ρs/ρf = 2) released at rest in a closed 64 × 192 box under gravity; the
/// vertical hydrodynamic force on it per step, and its std/mean over the last `window` steps.
Settling settle(const std::string& scheme, int steps, int window) {
  json j = {{"schema_version", 1},
            {"name", "settling"},
            {"domain", {{"size", {64e-4, 192e-4}}}},
            {"fluid", fluid(0.8, "trt", box("bounce_back"))},
            {"solids",
             {{"materials", {{"grain", material()}}},
              {"particles", {{{"material", "grain"}, {"position", {32.3e-4, 160.2e-4}}, {"radius", 6e-4}}}},
              {"gravity", {0.0, -ref().value("settling_gravity")}},
              {"substeps", 1}}},
            {"coupling", {{"scheme", scheme}}},
            {"stop", {{"steps", 10}}}};
  lbdem::Simulation sim(lbdem::load_scene_json(j));
  Settling out;
  const double y0 = sim.dem()->particles().y[0];
  try {
    for (int s = 0; s < steps; ++s) {
      sim.step();
      out.force.push_back(sim.dem()->particles().external_fy[0]);
    }
    sim.fluid()->check_health(steps);
    out.finished = true;
  } catch (const lbdem::NumericalError&) {
    return out;
  }
  out.fall = (y0 - sim.dem()->particles().y[0]) / 1e-4;
  double mean = 0.0, var = 0.0;
  for (int s = steps - window; s < steps; ++s) mean += out.force[std::size_t(s)];
  mean /= window;
  for (int s = steps - window; s < steps; ++s) var += std::pow(out.force[std::size_t(s)] - mean, 2);
  out.noise = std::sqrt(var / window) / std::abs(mean);
  return out;
}

TEST(CouplingSchemes, SettlingDiscForceNoise) {
  const int steps = int(ref().value("settling_steps")), window = int(ref().value("settling_window"));
  const Settling psm = settle("psm", steps, window);
  const Settling plain = settle("bounce_back_non_shell", steps, window);
  const Settling ladd = settle("ladd_shell", steps, window);
  ASSERT_TRUE(psm.finished) << "the psm settling run failed";
  ASSERT_TRUE(plain.finished);
  ASSERT_TRUE(ladd.finished) << "the ladd_shell settling run failed";
  results().inform("settling disc (ladd_shell): fall over " + std::to_string(steps) + " steps", ladd.fall,
                   "δx");
  results().inform("settling disc (ladd_shell): std/mean of F_y over the window / the non-shell scheme's",
                   ladd.noise / plain.noise);
  for (const double f : psm.force) ASSERT_TRUE(std::isfinite(f));
  results().inform("settling disc (psm): fall over " + std::to_string(steps) + " steps", psm.fall, "δx");
  results().inform("settling disc (bounce_back_non_shell): fall over " + std::to_string(steps) + " steps",
                   plain.fall, "δx");
  results().inform("settling disc (bounce_back_non_shell): std/mean of F_y over the last " +
                       std::to_string(window) + " steps",
                   plain.noise);
  results().expect("settling disc (psm): std/mean of F_y over the window / the non-shell scheme's",
                   psm.noise / plain.noise, "noise_ratio");
  std::vector<double> step, a, b;
  for (std::size_t s = 0; s < psm.force.size(); ++s)
    step.push_back(double(s + 1)), a.push_back(psm.force[s]), b.push_back(plain.force[s]);
  results().series("settling_force", {"step", "psm_fy_N", "non_shell_fy_N"}, {step, a, b});
}

}  // namespace

// ------------------------------------------------------------------------------------------
// The fluid snapshot shows where the bodies are, for every scheme (a node's `body`: its owning
// body or -1; psm's `solid_fraction`): with ladd_shell the discs' nodes stay fluid, so without
// it ParaView would show no disc at all.

TEST(CouplingSchemes, FluidSnapshotShowsTheBodies) {
  for (const std::string& scheme : lbdem::verify::schemes_under_test()) {
    const double r = 6.3;  // δx
    const json j = disc_scene("snapshot", 48e-4, 40e-4, fluid(0.8, "trt", box("bounce_back")),
                              json::array({prescribed_disc(24.2e-4, 20.3e-4, r * 1e-4, 0.001, 0.0)}),
                              {{"scheme", scheme}});
    const lbdem::Scene scene = lbdem::load_scene_json(j);
    lbdem::Simulation sim(scene);
    sim.step();
    const std::string dir = (std::filesystem::temp_directory_path() / ("lbdem_snapshot_" + scheme)).string();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    lbdem::VtkWriter(dir, scene, true).write(sim, "t");
    const std::string vti = dir + "/fluid_t00000001.vti";
    const std::vector<double> body = lbdem::verify::read_vtk_array(vti, "body");
    const auto* f = sim.fluid();
    ASSERT_EQ(body.size(), std::size_t(f->nx()) * std::size_t(f->ny())) << scheme;
    long disc = 0, expected = 0, other = 0;
    for (int y = 0; y < f->ny(); ++y)
      for (int x = 0; x < f->nx(); ++x) {
        const double b = body[std::size_t(x) + std::size_t(f->nx()) * std::size_t(y)];
        disc += b == 0.0;
        other += b != 0.0 && b != -1.0;
        // The nodes the scheme gives the disc: solid (bounce-back) or in its zone (Ladd).
        expected += scheme == "ladd_shell" ? f->zone(x, y) == 1 : f->is_solid(x, y);
      }
    EXPECT_EQ(other, 0) << scheme;
    // The streamed fields (a row at a time, io::LatticeRowField) against the whole-lattice
    // fields (Fluid::fields), converted to SI, the rest state where a node has none.
    {
      std::vector<double> rho, ux, uy;
      f->fields(rho, ux, uy);
      const auto& units = *sim.derived().units;
      const auto density = lbdem::verify::read_vtk_array(vti, "density_kg_m3");
      const auto pressure = lbdem::verify::read_vtk_array(vti, "pressure_gauge_Pa");
      const auto velocity = lbdem::verify::read_vtk_array(vti, "velocity_m_s");
      ASSERT_EQ(density.size(), rho.size()) << scheme;
      ASSERT_EQ(velocity.size(), 3 * rho.size()) << scheme;
      double worst = 0.0;
      auto against = [&](double written, double value) {
        const double v = double(float(value));
        worst = std::max(worst, std::abs(written - v) / std::max(std::abs(v), 1e-30));
      };
      for (std::size_t k = 0; k < rho.size(); ++k) {
        const bool rest = !std::isfinite(rho[k] + ux[k] + uy[k]);
        const double r0 = rest ? 1.0 : rho[k];
        against(density[k], units.density_to_si(r0));
        if (!rest) against(pressure[k], units.pressure_to_si((r0 - 1.0) / 3.0));
        against(velocity[3 * k], rest ? 0.0 : units.velocity_to_si(ux[k]));
        against(velocity[3 * k + 1], rest ? 0.0 : units.velocity_to_si(uy[k]));
        EXPECT_EQ(velocity[3 * k + 2], 0.0);
      }
      results().expect("snapshot (" + scheme + "): streamed fields against Fluid::fields, max relative", worst,
                       "snapshot_fields_text");
    }
    if (scheme == "psm") {
      EXPECT_EQ(disc, 0) << "psm's disc owns no node";
      double sum = 0.0;
      for (const double e : lbdem::verify::read_vtk_array(vti, "solid_fraction")) sum += e;
      results().expect_against("snapshot: psm Σ solid_fraction written (Float32) against π r_h²", sum,
                               std::numbers::pi * r * r, "snapshot_solid_fraction");
    } else {
      EXPECT_EQ(disc, expected) << scheme;
      EXPECT_GT(disc, 100) << scheme;  // π r² ≈ 125 nodes
      results().inform("snapshot: nodes shown as the disc (" + scheme + ")", double(disc));
    }
    std::filesystem::remove_all(dir);
  }
}

// ------------------------------------------------------------------------------------------
// psm's solid fraction computes the overlaps in parallel over the discs (more than 16384 cells)
// and takes them in the serial order: the partially saturated list and the loads must be the
// same bit for bit on 1 and 2 threads.
TEST(CouplingSchemes, PsmSolidFractionIsTheSameOnOneAndTwoThreads) {
  json particles = json::array();
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 8; ++k)
      particles.push_back({{"material", "grain"},
                           {"position", {(12.3 + 22.0 * i) * 1e-4, (12.7 + 22.0 * k) * 1e-4}},
                           {"radius", 9.1e-4},
                           {"velocity", {0.001 * std::sin(i + 2.0 * k), 0.001 * std::cos(3.0 * i - k)}},
                           {"angular_velocity", 2.0 * std::sin(1.0 * i * k)}});
  json j = {{"schema_version", 1},
            {"name", "psm_threads"},
            {"domain", {{"size", {180e-4, 180e-4}}}},
            {"fluid", fluid(0.8, "trt", box("bounce_back"))},
            {"solids", {{"materials", {{"grain", material()}}}, {"particles", particles}, {"substeps", 1}}},
            {"coupling", {{"scheme", "psm"}}},
            {"stop", {{"steps", 10}}}};
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    auto sim = std::make_unique<lbdem::Simulation>(lbdem::load_scene_json(j));
    for (int s = 0; s < 5; ++s) sim->step();
    return sim;
  };
  const int before = omp_get_max_threads();
  const auto one = run(1), two = run(2);
  omp_set_num_threads(before);
  const auto &pa = one->coupler()->partial_saturation(), &pb = two->coupler()->partial_saturation();
  // 64 discs of r_h = 9.1 δx: their boxes hold about 64 × 19² ≈ 23,000 cells, above the 16,384
  // from which the overlap pass runs in parallel. What the test can see of that is the number
  // of partially saturated nodes (≈ 64 π r_h² ≈ 16,600): the discs were all mapped.
  ASSERT_GT(pa.node.size(), 64u * 250u);
  EXPECT_EQ(pa.node, pb.node);
  EXPECT_EQ(pa.solid_fraction, pb.solid_fraction);
  EXPECT_EQ(one->coupler()->partial_owners(), two->coupler()->partial_owners());
  long differing = 0;
  for (std::size_t b = 0; b < one->coupler()->link_loads().size(); ++b) {
    const auto &la = one->coupler()->link_loads()[b], &lb = two->coupler()->link_loads()[b];
    differing += la.fx != lb.fx || la.fy != lb.fy || la.torque != lb.torque;
  }
  EXPECT_EQ(differing, 0);
  results().inform("psm: loads differing between 1 and 2 threads after 5 steps (64 discs)",
                   double(differing));
}
