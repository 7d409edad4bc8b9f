#pragma once
// The fluid's per-step health reduction (SPEC.md §6: a blow-up is caught before a bad state is
// written; issue 12). The stream–collide kernels (lattice/stream_collide.hpp) fold, over the
// nodes they collide, what the collision computed anyway (CollisionMoments,
// collision/collision.hpp): the largest 3/2 |u|² of the Guo velocity (eq. 4) and the smallest
// density ρ (eq. 6), and whether Σ δρ stayed finite (a NaN or ±Inf population anywhere makes
// the node's δρ, and so the sum, non-finite). Each thread keeps its partial in registers
// (HealthPartial, one per lane type) and the partials meet once per step, so a check every
// step costs a max, a min and an add per vector of nodes. The reduction only decides whether a
// node may be out of bound (StepHealth::may_fail); the full pass Fluid::check_health, which
// names the first such node and its quantity, then runs on the stored state and decides.
//
// The moments are those of the streamed populations f(t + 1), i.e. of the state the step
// stores (Guo: Σ f̃ e − F/2 = Σ f e + F/2), before the rounding into the storage precision.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "lbdem/collision/collision.hpp"
#include "lbdem/lattice/d2q9.hpp"

namespace lbdem::lbm {

namespace detail {
template <class V>
inline V lane_max(V a, V b) {
  if constexpr (std::is_arithmetic_v<V>)
    return a > b ? a : b;
  else
    return V(a.v > b.v ? a.v : b.v);
}
template <class V>
inline V lane_min(V a, V b) {
  if constexpr (std::is_arithmetic_v<V>)
    return a < b ? a : b;
  else
    return V(a.v < b.v ? a.v : b.v);
}
}  // namespace detail

/// One thread's running reduction, lane by lane (V: the arithmetic type, or a simd::Vec of it).
template <class V>
struct HealthPartial {
  V max_uu15 = V(0), min_rho = V(std::numeric_limits<double>::infinity()), sum_drho = V(0);
  [[gnu::always_inline]] inline void add(const CollisionMoments<V>& m) {
    max_uu15 = detail::lane_max(max_uu15, m.uu15);
    min_rho = detail::lane_min(min_rho, m.rho);
    sum_drho = sum_drho + m.drho;
  }
  /// The lanes of `mask` only (bit l: lane l; a vector V): the other lanes of a partial line
  /// were collided from zero populations, the rest state, and are no nodes of the lattice.
  [[gnu::always_inline]] inline void add_masked(CollisionMoments<V> m, unsigned mask) {
    static_assert(!std::is_arithmetic_v<V>);
    for (int l = 0; l < V::lanes; ++l)
      if (!(mask >> l & 1u))
        m.uu15.v[l] = 0, m.rho.v[l] = std::numeric_limits<double>::infinity(), m.drho.v[l] = 0;
    add(m);
  }
};

/// The reduction of one step over every node it collided.
struct StepHealth {
  double max_uu15 = 0.0;                                     // max 3/2 |u|²
  double min_rho = std::numeric_limits<double>::infinity();  // min ρ
  bool finite = true;                                        // every Σ δρ finite

  template <class V>
  void fold(const HealthPartial<V>& p) {
    if constexpr (std::is_arithmetic_v<V>) {
      max_uu15 = std::max(max_uu15, double(p.max_uu15));
      min_rho = std::min(min_rho, double(p.min_rho));
      finite = finite && std::isfinite(double(p.sum_drho));
    } else {
      for (int l = 0; l < V::lanes; ++l) {
        max_uu15 = std::max(max_uu15, double(p.max_uu15.v[l]));
        min_rho = std::min(min_rho, double(p.min_rho.v[l]));
        finite = finite && std::isfinite(double(p.sum_drho.v[l]));
      }
    }
  }
  void merge(const StepHealth& o) {
    max_uu15 = std::max(max_uu15, o.max_uu15);
    min_rho = std::min(min_rho, o.min_rho);
    finite = finite && o.finite;
  }

  /// Whether a node of the step may fail Fluid::check_health(·, mach_limit): a non-finite sum;
  /// a density below the smallest normal float, where 1/ρ (and so u) may already be infinite or
  /// NaN in either arithmetic — ρ ≤ 0 and a NaN velocity at finite populations both pass here —
  /// or a speed within 1 % of the bound c_s · mach_limit (the margin covers the rounding into
  /// the storage precision, from which check_health recomputes u). max_uu15 is never NaN
  /// unless a population is (then the sum is not finite); an infinite |u|² exceeds every bound.
  /// The largest Mach number of the step's nodes: |u| / c_s with |u|² = max_uu15 / (3/2).
  double max_mach() const { return std::sqrt(max_uu15 / 1.5 / d2q9::cs2); }
  bool may_fail(double mach_limit) const {
    const double u2 = max_uu15 / 1.5;
    const double bound = mach_limit * mach_limit * d2q9::cs2;
    return !finite || !(min_rho >= double(std::numeric_limits<float>::min())) || !(u2 <= 0.98 * bound);
  }
};

}  // namespace lbdem::lbm
