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

/// Folds the fluid nodes row by row: each row's accumulators start at zero and take
/// `add(macro, r)` for its fluid nodes in x order (rows in parallel); the rows are then merged
/// serially in y order by `merge(total, r)`. Deterministic for any thread count.
template <std::size_t N, class AddFn, class MergeFn>
std::array<double, N> fold_fluid_rows(const FluidState& state, int nx, int ny, AddFn&& add, MergeFn&& merge) {
  const Geometry& geo = state.geo;
  return state.visit([&](const auto& e) {
    std::vector<std::array<double, N>> rows(static_cast<std::size_t>(ny));
#pragma omp parallel for schedule(static)
    for (int y = 0; y < ny; ++y) {
      std::array<double, N> r{};
      for (int x = 0; x < nx; ++x)
        if (geo.fluid_like(x, y)) add(e.macro(x, y), r);
      rows[std::size_t(y)] = r;
    }
    std::array<double, N> total{};
    for (const auto& r : rows) merge(total, r);
    return total;
  });
}

/// Σ over the fluid nodes of what `add(macro, r)` adds to r, by rows.
template <std::size_t N, class AddFn>
std::array<double, N> sum_fluid_nodes(const FluidState& state, int nx, int ny, AddFn&& add) {
  return fold_fluid_rows<N>(state, nx, ny, add, [](std::array<double, N>& t, const std::array<double, N>& r) {
    for (std::size_t k = 0; k < N; ++k) t[k] += r[k];
  });
}

// The per-node terms the passes share, each in one place so that moments() adds what the
// separate passes add.
inline void add_mass(const Macro& m, double& drho, double& count) {
  drho += m.rho - 1.0;  // Σ δρ first, then the node count: the O(1) part's round-off stays out
  count += 1.0;
}
inline void add_momentum(const Macro& m, double& jx, double& jy) {
  jx = std::fma(m.rho, m.ux, jx);  // one rounding, whatever the vectoriser does
  jy = std::fma(m.rho, m.uy, jy);
}
inline double speed(const Macro& m) {
  return std::sqrt(m.ux * m.ux + m.uy * m.uy);
}

}  // namespace

double Fluid::total_mass() const {
  const auto s = sum_fluid_nodes<2>(*impl_, params_.nx, params_.ny,
                                    [](const Macro& m, std::array<double, 2>& r) { add_mass(m, r[0], r[1]); });
  return s[1] + s[0];
}

Vec Fluid::total_momentum() const {
  const auto s = sum_fluid_nodes<2>(*impl_, params_.nx, params_.ny,
                                    [](const Macro& m, std::array<double, 2>& r) { add_momentum(m, r[0], r[1]); });
  return {s[0], s[1]};
}

double Fluid::max_speed() const {
  return fold_fluid_rows<1>(
      *impl_, params_.nx, params_.ny, [](const Macro& m, std::array<double, 1>& r) { r[0] = std::max(r[0], speed(m)); },
      [](std::array<double, 1>& t, const std::array<double, 1>& r) { t[0] = std::max(t[0], r[0]); })[0];
}

Fluid::Moments Fluid::moments() const {
  // One pass: Σ(ρ − 1), the node count, Σρu (the accumulators of total_mass and total_momentum,
  // in their order), max |u| (max_speed's) and whether a node is not finite or has ρ ≤ 0.
  const auto t = fold_fluid_rows<6>(
      *impl_, params_.nx, params_.ny,
      [](const Macro& m, std::array<double, 6>& r) {
        add_mass(m, r[0], r[1]);
        add_momentum(m, r[2], r[3]);
        const double u = speed(m);
        r[4] = std::max(r[4], u);
        if (!std::isfinite(m.rho) || !(m.rho > 0.0) || !std::isfinite(u)) r[5] = 1.0;
      },
      [](std::array<double, 6>& sum, const std::array<double, 6>& r) {
        for (int k = 0; k < 4; ++k) sum[k] += r[k];
        sum[4] = std::max(sum[4], r[4]);
        sum[5] = std::max(sum[5], r[5]);
      });
  return Moments{t[1] + t[0], {t[2], t[3]}, t[4], t[5] == 0.0};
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
