// The velocities a scene is expected to reach (scene/velocity_estimates.hpp), moved out of
// scene/derived.cpp unchanged.
#include "lbdem/scene/velocity_estimates.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace lbdem {
namespace {

/// Faxén's wall factor Λ for a cylinder of diameter d midway between two plane walls a width W
/// apart (Happel & Brenner 1965, the drag F = 4πμU/Λ per unit length; research note
/// tools/research_coupled_refs.md §1): Λ = ln(W/d) − 0.9157 + 1.7244k² − 1.7302k⁴ + 2.4056k⁶ −
/// 4.5913k⁸, k = d/W. The series holds for k ≲ 0.5; beyond it Λ is taken at k = 0.5 (drag grows
/// with k, so the velocity it gives stays an upper bound).
double faxen_wall_factor(double d, double width) {
  const double k = std::min(d / width, 0.5), k2 = k * k;
  return -std::log(k) - 0.9157 + k2 * (1.7244 + k2 * (-1.7302 + k2 * (2.4056 - 4.5913 * k2)));
}

/// Terminal velocity of a disc (diameter d, buoyant acceleration g' = |ρs/ρf − 1| g) from a drag
/// law for a cylinder in unbounded flow: C_D = 1 + 10 Re^(−2/3) (White 1991, Viscous Fluid Flow,
/// eq. 3-225, 1 ≲ Re ≲ 2·10⁵), the force balance ½ρU²d C_D = Δρ g π d²/4, solved for U by
/// bisection. At Re < 1 this C_D is below Lamb's Oseen drag 8π/(Re(2.002 − ln Re)) (Stokes' paradox: no
/// finite 2D Stokes drag), so U is an over-estimate there — what a Mach check wants.
double drag_law_terminal_velocity(double g_reduced, double d, double nu) {
  auto excess = [&](double u) {  // (weight − drag) per unit length, over ρf d
    const double re = std::max(u * d / nu, 1e-12);
    return 0.25 * std::numbers::pi * g_reduced * d - 0.5 * u * u * (1.0 + 10.0 * std::pow(re, -2.0 / 3.0));
  };
  double lo = 0.0, hi = std::sqrt(0.5 * std::numbers::pi * g_reduced * d);  // C_D ≥ 1 bounds U
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

/// Largest speed the fluid is expected to reach [m/s] (for the Mach check). A scene's own
/// expected_max_velocity is its author's total and is used, with a note when the forcing's
/// open-channel estimate exceeds it (a porous medium slows the flow, an open channel does not).
/// `unbounded` is set for a body force with no wall across it: nothing bounds that flow.
double estimate_max_velocity(const Scene& sc, std::vector<std::string>& notes, bool& unbounded) {
  const auto& f = *sc.fluid;
  double u = std::hypot(f.initial_velocity[0], f.initial_velocity[1]);
  for (const auto& b : f.boundaries) u = std::max(u, std::hypot(b.velocity[0], b.velocity[1]));
  // Plane Poiseuille estimate u_max = g H² / (8ν) across the walled direction, with the body
  // acceleration g = a − ∇p/ρ0 (a conservative bound for porous media: the open channel).
  Vec2 g = fluid_acceleration(f);
  // Pressure boundaries drive a gradient Δp/L as well.
  for (int axis = 0; axis < 2; ++axis) {
    const auto& lo = f.boundaries[2 * axis];
    const auto& hi = f.boundaries[2 * axis + 1];
    if (lo.type == FluidBoundary::Type::Pressure && hi.type == FluidBoundary::Type::Pressure)
      g[axis] += (lo.pressure - hi.pressure) / (f.density * sc.domain.size[axis]);
  }
  for (int axis = 0; axis < 2; ++axis) {
    if (g[axis] == 0) continue;
    const int other = 1 - axis;
    const bool walled = f.boundaries[2 * other].type == FluidBoundary::Type::BounceBack;
    const double h = sc.domain.size[other];
    if (walled) {
      u = std::max(u, std::abs(g[axis]) * h * h / (8.0 * f.viscosity));
      notes.push_back(std::string("u_max estimated as plane Poiseuille g H^2/(8 nu) along ") +
                      (axis ? "y" : "x"));
    } else {
      unbounded = true;
    }
  }
  if (f.expected_max_velocity > 0) {
    notes.push_back("expected maximum velocity given by the scene");
    if (u > f.expected_max_velocity)
      notes.push_back("the forcing's open-channel estimate exceeds the scene's expected_max_velocity");
    return f.expected_max_velocity;
  }
  return u;
}

/// Largest terminal settling velocity of the discs of a coupled scene [m/s] (issue 9 item 5):
/// for a disc between two walls across gravity, the smaller of the Faxén Stokes estimate
/// U = g' d² Λ/(16ν) (inertia only adds drag) and the drag-law one (walls only add drag), both
/// upper bounds; without walls across, the drag-law estimate alone.
double estimate_settling_velocity(const Scene& sc, std::vector<std::string>& notes) {
  if (!sc.fluid || !sc.solids || sc.solids->particles.empty()) return 0.0;
  const auto& f = *sc.fluid;
  const auto& s = *sc.solids;
  const double g = std::hypot(s.gravity[0], s.gravity[1]);
  if (g == 0) return 0.0;
  const int axis = std::abs(s.gravity[0]) >= std::abs(s.gravity[1]) ? 0 : 1;  // along gravity
  const int across = 1 - axis;
  const bool walled = f.boundaries[2 * across].type == FluidBoundary::Type::BounceBack &&
                      f.boundaries[2 * across + 1].type == FluidBoundary::Type::BounceBack;
  const double width = sc.domain.size[across];
  double u = 0.0;
  for (const auto& p : s.particles) {
    const double g_reduced = std::abs(s.materials.at(p.material).density / f.density - 1.0) * g;
    const double d = 2.0 * p.radius;
    double up = drag_law_terminal_velocity(g_reduced, d, f.viscosity);
    if (walled && d < width)
      up = std::min(up, g_reduced * d * d * faxen_wall_factor(d, width) / (16.0 * f.viscosity));
    u = std::max(u, up);
  }
  if (u > 0) {
    std::ostringstream m;
    m.precision(3);
    m << "settling velocity estimated as " << u << " m/s ("
      << (walled ? "min of Faxen wall-corrected Stokes and " : "") << "drag law C_D = 1 + 10 Re^(-2/3))";
    notes.push_back(m.str());
  }
  return u;
}

}  // namespace lbdem
