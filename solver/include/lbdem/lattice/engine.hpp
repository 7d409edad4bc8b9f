#pragma once
// The fluid's engine of one storage precision (internal to lbm::Fluid, lattice/fluid.hpp): the
// state f̃(t) in two lattices and the time step — the halo copy and eq. (16) on the boundary
// links (boundary/), then the fused stream–collide kernel (lattice/stream_collide.hpp) of the
// collision operator (eq. 1, collision/collision.hpp), chosen once per step outside the loops.
// Macroscopic fields by the Guo identities: ρ = Σ f̃ (eq. 6), ρu = Σ f̃ e − F/2.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>

#include "lbdem/boundary/bounce_back.hpp"
#include "lbdem/boundary/boundary.hpp"
#include "lbdem/boundary/halo.hpp"
#include "lbdem/collision/collision.hpp"
#include "lbdem/core/archive.hpp"
#include "lbdem/lattice/geometry.hpp"
#include "lbdem/lattice/stream_collide.hpp"
#include "lbdem/lattice/stream_collide_psm.hpp"

namespace lbdem::lbm {

/// Lattices larger than this use non-temporal stores (they cannot stay in the last-level cache
/// between steps anyway; below it the write-allocate traffic hits the cache and is cheaper).
inline constexpr std::size_t kStreamingStoreBytes = std::size_t(48) << 20;

/// Below this many fluid nodes a step runs on one thread: an OpenMP fork-join (a few µs, much
/// more when the cores are shared) costs more than updating the nodes. Issue 11's thread floor
/// (2 threads ≥ 0.95 × 1 thread), bench_lbm_kernel and bench_coupling BM_SceneThreads, 2 cores,
/// OMP_WAIT_POLICY=passive (git 562bbce): at 256² = 65,536 nodes 2 threads ran at 0.80–1.25 of
/// one (double) and 0.60–0.91 (float arithmetic); dkt_paper's 160,000 nodes gained 1.46×, the
/// 1024² lattice 1.4–1.8×. A node in float arithmetic costs about half a double one, so the
/// break-even lattice is about twice as large.
inline constexpr std::size_t kParallelNodes = 131072;
inline constexpr std::size_t kParallelNodesFloatArithmetic = 262144;

/// Density and Guo velocity of a node, in double whatever the storage precision.
struct Macro {
  double rho, ux, uy;
};

template <class T>
class Engine {
 public:
  explicit Engine(const FluidParams& p) : params_(p), a_(p.nx, p.ny), b_(p.nx, p.ny) {
    streaming_ =
        p.stores == FluidParams::Stores::Streaming ||
        (p.stores == FluidParams::Stores::Auto && 2 * d2q9::Q * a_.size() * sizeof(T) > kStreamingStoreBytes);
    // First touch in parallel, row by row as the kernel runs, then the initial state.
    init_lattice(a_);
    init_lattice(b_);
  }

  /// `partial`: the partially saturated nodes of the coupling, or nullptr (the plain fluid).
  template <bool Reference>
  void step(Geometry& geo, LinkExchange* exchange, PartialSaturation* partial = nullptr) {
    if (geo.dirty) geo.rebuild(params_);
    partial_ = partial;
    copy_periodic_halo(a_, params_.boundaries);
    bounce_back_.template apply<Reference>(a_, geo, exchange);
    if constexpr (std::is_same_v<T, float>) {
      if (params_.float_rounding == FluidParams::FloatRounding::Stochastic) {
        // Double arithmetic, unbiased rounding into float (stream_collide.hpp).
        health_ = collide_with<Reference, double>(geo, StochasticRounding{step_seed()});
      } else {
        health_ = collide_with<Reference, float>(geo, RoundToNearest{});
      }
    } else {
      health_ = collide_with<Reference, double>(geo, RoundToNearest{});
    }
    // The partially saturated nodes over what the kernel stored (lattice/stream_collide_psm.hpp),
    // with this step's operator and rounding. Out of line and called here, not next to the
    // kernels: a call site or an operator built beside them changes how GCC inlines the kernels
    // (measured: one more collide inlined), and the plain fluid's kernels must compile as
    // without the method (checked instruction by instruction).
    if (partial_) health_.merge(stream_collide_psm<Reference>(a_, b_, geo, *partial_, params_, step_seed()));
    ++step_count_;
    std::swap(a_, b_);
  }

  /// The last step's health reduction over the nodes it collided (lattice/step_health.hpp).
  const StepHealth& step_health() const { return health_; }

  Macro macro(int x, int y) const {
    const std::size_t n = a_.index(x, y);
    double drho = 0.0, jx = 0.0, jy = 0.0;
    for (int i = 0; i < d2q9::Q; ++i) {
      const double g = a_.at(i, n);
      drho += g;
      jx += d2q9::ex[i] * g;
      jy += d2q9::ey[i] * g;
    }
    const double rho = 1.0 + drho;
    // Post-collision storage: Σ f̃ e = ρu + F/2 (collision/collision.hpp).
    return {rho, (jx - 0.5 * params_.body_force[0]) / rho, (jy - 0.5 * params_.body_force[1]) / rho};
  }
  /// Eq. (16)'s (f̃_α, f_ᾱ) of link l from the current state (boundary/bounce_back.hpp).
  std::pair<T, T> bounced_pair(const BoundaryLink& l, const Vec& u_w) const {
    return lbm::bounced_pair(a_, l, u_w);
  }
  double population(int x, int y, int i) const { return double(a_.at(i, a_.index(x, y))) + d2q9::w[i]; }
  void set_population(int x, int y, int i, double f) { a_.at(i, a_.index(x, y)) = T(f - d2q9::w[i]); }
  void set_equilibrium(int x, int y, double rho, Vec u) {
    const double ux = u[0] + 0.5 * params_.body_force[0] / rho, uy = u[1] + 0.5 * params_.body_force[1] / rho;
    for (int i = 0; i < d2q9::Q; ++i)
      a_.at(i, a_.index(x, y)) = T(d2q9::equilibrium_deviation<double>(i, rho - 1.0, ux, uy));
  }

  /// Checkpoint (io/checkpoint.hpp): both lattices whole (halo and padding included) and the
  /// step count (the stochastic rounding's seed). The bounce-back's link index is rebuilt from
  /// the geometry at the next step, as after any geometry change.
  void save(ArchiveWriter& w) const {
    w.value(a_.size());
    w.bytes(a_.dir(0), d2q9::Q * a_.size() * sizeof(T));
    w.bytes(b_.dir(0), d2q9::Q * b_.size() * sizeof(T));
    w.value(step_count_);
  }
  void load(ArchiveReader& r) {
    if (r.value<std::size_t>() != a_.size())
      throw CheckpointError("the checkpoint's lattice has another size");
    r.bytes(a_.dir(0), d2q9::Q * a_.size() * sizeof(T));
    r.bytes(b_.dir(0), d2q9::Q * b_.size() * sizeof(T));
    r.value(step_count_);
    bounce_back_ = BounceBack<T>{};
    health_ = StepHealth{};
  }

 private:
  void init_lattice(Populations<T>& pop) {
    const double rho = params_.initial_density;
    const double ux = params_.initial_velocity[0] + 0.5 * params_.body_force[0] / rho;
    const double uy = params_.initial_velocity[1] + 0.5 * params_.body_force[1] / rho;
    T geq[d2q9::Q];
    for (int i = 0; i < d2q9::Q; ++i) geq[i] = T(d2q9::equilibrium_deviation<double>(i, rho - 1.0, ux, uy));
    const int rows = params_.ny + 2;
    const std::size_t stride = static_cast<std::size_t>(pop.stride());
#pragma omp parallel for schedule(static)
    for (int r = 0; r < rows; ++r)
      for (int i = 0; i < d2q9::Q; ++i) std::fill_n(pop.dir(i) + r * stride, stride, geq[i]);
  }

  /// A different 64-bit seed per step (splitmix64 of the step count).
  std::uint64_t step_seed() const {
    return StochasticRounding::mix(static_cast<std::uint64_t>(step_count_) + 0x9E3779B97F4A7C15ull);
  }

  template <bool Reference, class C, class Rounding>
  StepHealth collide_with(const Geometry& geo, const Rounding& rounding) {
    switch (params_.collision) {
      case CollisionOperator::BGK:
        return stream_collide<Reference>(
            geo, BGK<C>(params_.tau, params_.body_force[0], params_.body_force[1]), rounding);
      case CollisionOperator::TRT:
        return stream_collide<Reference>(
            geo, TRT<C>(params_.tau, params_.trt_magic, params_.body_force[0], params_.body_force[1]),
            rounding);
      case CollisionOperator::MRT:
        return stream_collide<Reference>(
            geo,
            MRT<C>(params_.tau, params_.trt_magic, params_.mrt_bulk_rate, params_.mrt_epsilon_rate,
                   params_.body_force[0], params_.body_force[1]),
            rounding);
    }
    throw std::logic_error("unknown collision operator");
  }

  /// Factor on a Zou–He side's velocity at node (x, y) in the step being computed: 1, or
  /// 4 s (1 − s) for the parabolic profile (VelocityProfile, lattice/params.hpp), s = (t + ½)/n
  /// across the side, so that the profile vanishes on the halfway walls of the other axis; times
  /// the start-up ramp ½(1 − cos(π t/T)) while t < T (a smooth start excites no sound waves
  /// between the inflow and the outflow, which an impulsive one leaves ringing for ~ L²/ν).
  double inflow_profile(const BoundaryParams& bp, int side, int x, int y) const {
    double f = 1.0;
    if (bp.profile == VelocityProfile::Parabolic) {
      const bool x_side = side == kXMin || side == kXMax;
      const double s = ((x_side ? y : x) + 0.5) / (x_side ? params_.ny : params_.nx);
      f = 4.0 * s * (1.0 - s);
    }
    const double t = double(step_count_ + 1);
    if (t < bp.ramp_steps) f *= 0.5 * (1.0 - std::cos(3.14159265358979323846 * t / bp.ramp_steps));
    return f;
  }

  template <bool Reference, class Op, class Rounding>
  StepHealth stream_collide(const Geometry& geo, const Op& op, const Rounding& rounding) {
    using C = typename Op::value_type;
    auto zou_he = [&](int x, int y, C(&g)[d2q9::Q]) {
      const int side = geo.zou_he_side(x, y, params_);
      const BoundaryParams& bp = params_.boundaries[side];
      const double scale = inflow_profile(bp, side, x, y);
      zou_he::apply<C>(side, bp.type == BoundaryType::Pressure, C(bp.density), C(scale * bp.velocity[0]),
                       C(scale * bp.velocity[1]), op.force_x, op.force_y, g);
    };
    if constexpr (Reference) {
      return stream_collide_reference(a_, b_, geo.flags, op, zou_he, rounding);
    } else {
      const bool parallel =
          geo.fluid_nodes >= (sizeof(C) == sizeof(float) ? kParallelNodesFloatArithmetic : kParallelNodes);
      const bool links = bounce_back_.take_resting_in_kernel();
      LinkExchange* exchange = bounce_back_.take_exchange_in_kernel();
      auto before_row = [&](int y) {
        if (links) bounce_back_.resting_links_of_row(a_, y);
        if (exchange) BounceBack<T>::exchange_links_of_row(a_, geo, *exchange, y);
      };
      // Solids inside the rows (more runs than rows): the partial lines' destinations are
      // prefetched (stream_collide.hpp). Sand scene at the paper's resolution, 1 thread: fluid
      // phase 20.7–21.2 → 18.7 ms (bench_coupling, alternated).
      const bool porous = geo.runs.size() > std::size_t(geo.ny);
      auto kernel = [&]<bool NonTemporal, bool Porous>() {
        return stream_collide_fast<NonTemporal, Porous>(a_, b_, geo.runs, geo.row_runs, op, rounding,
                                                        parallel, before_row);
      };
      StepHealth health = streaming_ ? (porous ? kernel.template operator()<true, true>()
                                               : kernel.template operator()<true, false>())
                                     : (porous ? kernel.template operator()<false, true>()
                                               : kernel.template operator()<false, false>());
      HealthPartial<C> zou_he_health;
      for (const auto& z : geo.zou_he_nodes)
        stream_collide_node(a_, b_, z.x, z.y, op, zou_he, rounding, zou_he_health);
      health.fold(zou_he_health);
      return health;
    }
  }

  FluidParams params_;
  Populations<T> a_, b_;  // a_: state at time t (post-collision); b_: written by the next step
  bool streaming_ = false;
  std::int64_t step_count_ = 0;
  BounceBack<T> bounce_back_;
  PartialSaturation* partial_ = nullptr;  // of the current step (last: the kernels' offsets unchanged)
  StepHealth health_;                     // of the last step
};

/// What lbm::Fluid holds behind its facade: the geometry and the engine of the chosen precision.
struct FluidState {
  Geometry geo;
  std::variant<Engine<double>, Engine<float>> engine;
  LinkExchange* link_exchange = nullptr;
  PartialSaturation* partial = nullptr;

  static std::variant<Engine<double>, Engine<float>> make(const FluidParams& p) {
    if (p.precision == Precision::Float)
      return std::variant<Engine<double>, Engine<float>>(std::in_place_index<1>, p);
    return std::variant<Engine<double>, Engine<float>>(std::in_place_index<0>, p);
  }
  explicit FluidState(const FluidParams& p) : geo(p), engine(make(p)) {}
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), engine);
  }
  template <class F>
  decltype(auto) visit(F&& f) {
    return std::visit(std::forward<F>(f), engine);
  }
};

}  // namespace lbdem::lbm
