// Diagnostics of the fluid (lattice/fluid.hpp): total mass Σ ρ (eq. 6) and momentum Σ ρu (Guo,
// ρu = Σ f e + F/2) over the fluid nodes, the largest speed and Mach number, and the health
// check that stops a run at the first non-finite or over-Mach node (SPEC.md §5), run every step
// when the kernels' own reduction (lattice/step_health.hpp) flags the step. The sums are
// per-row partial sums combined serially, deterministic for any thread count.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/lattice/engine.hpp"
#include "lbdem/lattice/fluid.hpp"

namespace lbdem::lbm {
namespace {

/// Σ over the fluid nodes of what `add(macro, r)` adds to r, by rows.
template <class AddFn>
std::array<double, 3> sum_fluid_nodes(const FluidState& state, int nx, int ny, AddFn&& add) {
  const Geometry& geo = state.geo;
  return state.visit([&](const auto& e) {
    std::vector<std::array<double, 3>> rows(static_cast<std::size_t>(ny));
#pragma omp parallel for schedule(static)
    for (int y = 0; y < ny; ++y) {
      std::array<double, 3> r{0.0, 0.0, 0.0};
      for (int x = 0; x < nx; ++x)
        if (geo.fluid_like(x, y)) add(e.macro(x, y), r);
      rows[std::size_t(y)] = r;
    }
    std::array<double, 3> total{0.0, 0.0, 0.0};
    for (const auto& r : rows)
      for (int k = 0; k < 3; ++k) total[k] += r[k];
    return total;
  });
}

}  // namespace

double Fluid::total_mass() const {
  // Σ δρ first, then add the node count: keeps the round-off of the O(1) part out of the sum.
  const auto s =
      sum_fluid_nodes(*impl_, params_.nx, params_.ny, [](const Macro& m, std::array<double, 3>& r) {
        r[0] += m.rho - 1.0;
        r[1] += 1.0;
      });
  return s[1] + s[0];
}

Vec Fluid::total_momentum() const {
  const auto s =
      sum_fluid_nodes(*impl_, params_.nx, params_.ny, [](const Macro& m, std::array<double, 3>& r) {
        r[0] = std::fma(m.rho, m.ux, r[0]);  // one rounding, whatever the vectoriser does
        r[1] = std::fma(m.rho, m.uy, r[1]);
      });
  return {s[0], s[1]};
}

double Fluid::max_speed() const {
  const Geometry& geo = impl_->geo;
  const int nx = params_.nx, ny = params_.ny;
  return impl_->visit([&](const auto& e) {
    double vmax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : vmax)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (geo.fluid_like(x, y)) {
          const auto m = e.macro(x, y);
          vmax = std::max(vmax, std::sqrt(m.ux * m.ux + m.uy * m.uy));
        }
    return vmax;
  });
}

Fluid::Moments Fluid::moments() const {
  const Geometry& geo = impl_->geo;
  const int nx = params_.nx, ny = params_.ny;
  return impl_->visit([&](const auto& e) {
    // Per row: Σ(ρ − 1), the node count, Σρu_x, Σρu_y (the accumulators of total_mass and
    // total_momentum, in their order), max |u| and finiteness; the rows combined serially.
    std::vector<std::array<double, 4>> rows(static_cast<std::size_t>(ny));
    double vmax = 0.0;
    int bad = 0;
#pragma omp parallel for schedule(static) reduction(max : vmax) reduction(| : bad)
    for (int y = 0; y < ny; ++y) {
      std::array<double, 4> r{0.0, 0.0, 0.0, 0.0};
      for (int x = 0; x < nx; ++x)
        if (geo.fluid_like(x, y)) {
          const auto m = e.macro(x, y);
          r[0] += m.rho - 1.0;
          r[1] += 1.0;
          r[2] = std::fma(m.rho, m.ux, r[2]);
          r[3] = std::fma(m.rho, m.uy, r[3]);
          const double speed = std::sqrt(m.ux * m.ux + m.uy * m.uy);
          vmax = std::max(vmax, speed);
          bad |= int(!std::isfinite(m.rho) || !(m.rho > 0.0) || !std::isfinite(speed));
        }
      rows[std::size_t(y)] = r;
    }
    std::array<double, 4> total{0.0, 0.0, 0.0, 0.0};
    for (const auto& r : rows)
      for (int k = 0; k < 4; ++k) total[k] += r[k];
    return Moments{total[1] + total[0], {total[2], total[3]}, vmax, bad == 0};
  });
}

double Fluid::max_mach() const {
  return max_speed() / std::sqrt(d2q9::cs2);
}

std::size_t Fluid::fluid_node_count() const {
  if (impl_->geo.dirty) impl_->geo.rebuild(params_);
  return impl_->geo.fluid_nodes;
}

StepHealth Fluid::step_health() const {
  return impl_->visit([](const auto& e) { return e.step_health(); });
}

void Fluid::check_step_health(std::int64_t step, double mach_limit) const {
  if (step_health().may_fail(mach_limit)) check_health(step, mach_limit);
}

void Fluid::check_health(std::int64_t step, double mach_limit) const {
  const Geometry& geo = impl_->geo;
  const int nx = params_.nx, ny = params_.ny;
  const double cs = std::sqrt(d2q9::cs2);
  // First bad node in row-major order, found with a min-reduction (deterministic).
  const long long none = static_cast<long long>(nx) * ny;
  long long first_bad = none;
  impl_->visit([&](const auto& e) {
#pragma omp parallel for schedule(static) reduction(min : first_bad)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (!geo.fluid_like(x, y)) continue;
        const auto m = e.macro(x, y);
        const double speed = std::sqrt(m.ux * m.ux + m.uy * m.uy);
        if (!std::isfinite(m.rho) || !(m.rho > 0.0) || !std::isfinite(speed) || speed / cs > mach_limit) {
          first_bad = std::min(first_bad, static_cast<long long>(x) + static_cast<long long>(nx) * y);
          break;
        }
      }
  });
  if (first_bad == none) return;
  const int x = static_cast<int>(first_bad % nx), y = static_cast<int>(first_bad / nx);
  const auto m = impl_->visit([&](const auto& e) { return e.macro(x, y); });
  const double speed = std::sqrt(m.ux * m.ux + m.uy * m.uy);
  std::ostringstream place, quantity;
  place << "node (" << x << ", " << y << ")";
  quantity.precision(6);
  if (!std::isfinite(m.rho) || !(m.rho > 0.0))
    quantity << "density = " << m.rho;
  else if (!std::isfinite(speed))
    quantity << "velocity = (" << m.ux << ", " << m.uy << ")";
  else
    quantity << "Mach = " << speed / cs << " above the bound " << mach_limit;
  throw NumericalError(step, place.str(), quantity.str());
}

}  // namespace lbdem::lbm
