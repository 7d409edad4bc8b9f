#pragma once
// The Sangani & Acrivos (1982) periodic square array of cylinders, one scheme and one resolution:
// K = F/(μU), the drag per unit length of a fixed cylinder of solid fraction c in the middle of a
// periodic n × n cell, over μ and the superficial velocity (Sangani & Acrivos's Table 1). Shared
// by coupling_schemes (Verification 4: c = 0.05 … 0.5 per scheme) and accuracy_cost
// (Verification 8: the K error at c = 0.2 against wall time). The step budget and the steady
// criterion are coupling_momentum's (reference-data/coupling_momentum/meta.json), so the three
// cases run the array the same way.
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/simulation.hpp"
#include "reference.hpp"

namespace lbdem::verify {

struct SquareArrayRun {
  double k = 0.0;           // F/(μU)
  long steps = 0;           // LBM steps until K was steady (or the budget ran out)
  double node_updates = 0;  // the fluid's node updates: the run's cost independent of the load
  double solid_nodes = 0;   // nodes the mapping marked solid (bounce-back schemes; psm: none)
};

/// TRT at τ = 1, body-force driven (g L² = K_ref ν U for U ≈ 1e-4 δx/δt, Re = 2aU/ν ≈ 1e-2, so the
/// flow is Stokes flow). F = the disc's hydrodynamic load plus the coupler's background pressure
/// force (the body force acts on the fluid nodes only; with the background term F is the mean
/// pressure gradient times L², Sangani & Acrivos's convention); U = the mean of u_x over all n²
/// nodes (superficial: a solid node moves at the disc's velocity, 0; a partially saturated node's
/// u is the mixture of fluid and solid velocity in its cell). K is steady when it changes by less
/// than steady_tolerance over 200 steps. `offset` moves the disc's centre by (offset, offset) δx
/// from the cell's middle: the same array on another staircase.
inline SquareArrayRun square_array(const std::string& scheme, int n, double c, double k_ref,
                                   double offset = 0.0) {
  using nlohmann::json;
  const double dx = 1e-4, length = n * dx, nu = 1e-6, tau = 1.0;
  const double radius = length * std::sqrt(c / std::numbers::pi);
  const double dt = (tau - 0.5) * dx * dx / (3 * nu);
  const double u_target = 1e-4 * dx / dt;
  const double g = k_ref * nu * u_target / (length * length);
  const json periodic = {{"type", "periodic"}};
  const json j = {
      {"schema_version", 1},
      {"name", "cylinder_array"},
      {"domain", {{"size", {length, length}}}},
      {"fluid",
       {{"density", 1000.0},
        {"viscosity", nu},
        {"dx", dx},
        {"tau", tau},
        {"collision", {{"operator", "trt"}}},
        {"expected_max_velocity", 10 * u_target},
        {"boundaries", {{"x_min", periodic}, {"x_max", periodic}, {"y_min", periodic}, {"y_max", periodic}}},
        {"body_acceleration", {g, 0.0}}}},
      {"solids",
       {{"materials", {{"grain", {{"density", 2000.0}, {"kn", 10.0}, {"damping_ratio", 0.1}}}}},
        {"particles",
         {{{"material", "grain"},
           {"position", {0.5 * length + offset * dx, 0.5 * length + offset * dx}},
           {"radius", radius},
           {"fixed", true}}}},
        {"substeps", 1}}},
      {"coupling", {{"scheme", scheme}}},
      {"stop", {{"steps", 10}}}};
  lbdem::Simulation sim(lbdem::load_scene_json(j));
  const double nu_lat = (tau - 0.5) / 3.0;
  const Reference& cm = Reference::of("coupling_momentum");
  const long max_steps = long(cm.value("max_diffusive_times") * n * n / nu_lat);
  SquareArrayRun r;
  double last = 0.0;
  for (long s = 1; s <= max_steps; ++s) {
    sim.step();
    r.steps = s;
    if (s % 200 != 0) continue;
    std::vector<double> rho, ux, uy;
    sim.fluid()->fields(rho, ux, uy);
    double sum = 0.0;
    for (const double u : ux) sum += u;
    const auto* cp = sim.coupler();
    r.k = (cp->link_loads()[0].fx + cp->background_loads()[0].fx) / (nu_lat * sum / double(n * n));
    if (std::abs(r.k - last) < cm.value("steady_tolerance") * std::abs(r.k)) break;
    last = r.k;
  }
  r.node_updates = sim.fluid_node_updates();
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) r.solid_nodes += sim.fluid()->is_solid(x, y) ? 1.0 : 0.0;
  return r;
}

}  // namespace lbdem::verify
