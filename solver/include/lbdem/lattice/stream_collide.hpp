#pragma once
// The stream–collide kernels (pull form): a node gathers f_i(x, t+1) = f̃_i(x − e_i, t) from
// its neighbours (streaming), collides, and stores f̃(x, t+1) at its own place in the second
// lattice. Boundary values have been written into halo and solid slots beforehand
// (boundary/halo.hpp, boundary/bounce_back.hpp), so both kernels are branch-free over fluid nodes.
//
// Memory traffic per update (SPEC.md §5): 9 reads + 9 writes = 144 B (double) / 72 B (float).
// Ordinary stores add a write-allocate read of every destination line (216 B / 108 B); the fast
// kernel avoids it with AVX-512 non-temporal stores, which bypass the cache. On lattices that fit
// in the last-level cache ordinary stores are faster, so that is a run-time choice.
//
// Design of the fast kernel, and why (measured with benchmarks/lbm_kernel.cpp BM_LbmLimits, the
// kernel against a "kernel-shaped copy" — the same loop with a collision that does nothing —
// and a plain copy, interleaved; figures in benchmarks/README.md):
//  - A row is cut into 64-byte destination lines (8 doubles / 16 floats). Each line is loaded
//    into vector registers from the nine shifted source streams, collided there (the operators
//    are templates on their lane type, simd::Vec) and stored straight from the registers with
//    non-temporal stores. The previous design — collide a 256-node chunk into an L1 buffer, then
//    stream the buffer out — alternated a load-only and a store-only phase; its kernel-shaped
//    copy reached only ≈ 0.57 of the copy bandwidth, the register design's ≈ 1.1–1.2.
//  - Software prefetch kPrefetchLines ahead on the nine source streams.
//  - Measured (4096², 2 threads, git 1d193f8): the kernel-shaped copy runs at 0.9–1.25 of the
//    copy, so the access pattern is no longer the limit. The double kernel reaches 0.66–0.68 of
//    the roofline (271 MLUPS): its arithmetic (≈ 190 instructions per line of 8 nodes; in cache
//    255 MLUPS on one thread, only 1.1× the single-thread copy roofline) overlaps the memory
//    stream only partly (kernel / kernel-shaped copy 0.56–0.75). The default float path (double
//    arithmetic + stochastic rounding) is compute-bound at 0.45–0.49 of its roofline (370 MLUPS,
//    1.4× double); float-nearest reaches 0.70 (562 MLUPS) but is not accurate enough.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "lbdem/lattice/d2q9.hpp"
#include "lbdem/lattice/populations.hpp"
#include "lbdem/lattice/simd.hpp"
#include "lbdem/lattice/step_health.hpp"
#include "lbdem/lattice/storage_rounding.hpp"

namespace lbdem::lbm {

/// Consecutive fluid nodes [x_begin, x_end) of row y: the unit of work of the fast kernel.
struct FluidRun {
  int y, x_begin, x_end;
};

/// Collides one node with the vector lane type: broadcast into a simd::Vec, collide, take lane 0.
/// Every path (reference, fast, Zou–He nodes, the ends of runs) collides through the same vector
/// code, because GCC contracts a·b + c into FMAs differently in scalar and in vector code (the
/// results then differ in the last bit); this keeps fast and reference bitwise equal. The empty
/// asm hides that the lanes are equal, which would let the compiler fold the vector operations
/// back into scalar ones (and contract those differently).
template <class Op>
inline CollisionMoments<typename Op::value_type> collide_node(const Op& op,
                                                              typename Op::value_type (&g)[d2q9::Q]) {
  using V = simd::Vec<typename Op::value_type>;
  V lanes[d2q9::Q];
#pragma GCC unroll 9
  for (int i = 0; i < d2q9::Q; ++i) {
    lanes[i] = V(g[i]);
#if defined(__AVX512F__)
    asm("" : "+v"(lanes[i].v));  // the vector stays in its zmm register
#else
    asm("" : "+m"(lanes[i].v));  // without AVX-512 a 64-byte vector is not one register
#endif
  }
  const auto m = op.collide(lanes);
#pragma GCC unroll 9
  for (int i = 0; i < d2q9::Q; ++i) g[i] = lanes[i].v[0];
  return {m.rho.v[0], m.drho.v[0], m.uu15.v[0]};
}

namespace detail {

inline void store_fence() {
#if defined(__AVX512F__)
  _mm_sfence();  // non-temporal stores are weakly ordered: publish them before the barrier
#endif
}

/// Row pointers of the fast kernel: from[i] + x is where node (x, y) pulls direction i from,
/// to[i] + x where it stores it.
template <class T>
struct RowPointers {
  const T* from[d2q9::Q];
  T* to[d2q9::Q];
  RowPointers(const Populations<T>& src, Populations<T>& dst, int y) {
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i) {
      from[i] = src.dir(i) + src.index(-d2q9::ex[i], y - d2q9::ey[i]);
      to[i] = dst.dir(i) + dst.index(0, y);
    }
  }
};

/// Software prefetch distance of the fast kernel, in cache lines ahead on each of the nine source
/// streams (1 KiB in double). The hardware prefetchers alone do not keep nine read streams per
/// core ahead when the loads are spread between ~25 instructions of arithmetic per node.
inline constexpr int kPrefetchLines = 16;

/// Walks the lines of the fluid runs kPrefetchLines ahead of the kernel, across solid gaps and
/// row ends, so that prefetches fetch the fluid nodes the kernel will read next and not the
/// solid nodes between runs (which are never read). Lines are counted from the aligned line
/// that holds a run's first node.
class PrefetchCursor {
 public:
  PrefetchCursor(const std::vector<FluidRun>& runs, int first_run, int line)
      : runs_(runs), r_(first_run), line_(line) {
    if (r_ < static_cast<int>(runs_.size())) x_ = runs_[r_].x_begin / line_ * line_;
    for (int k = 0; k < kPrefetchLines; ++k) advance();
  }
  bool valid() const { return r_ < static_cast<int>(runs_.size()); }
  /// Whether the cursor's line is a partial one (a run's end inside it): stored with ordinary
  /// masked stores, which first read their lines.
  bool partial() const { return x_ < runs_[r_].x_begin || x_ + line_ > runs_[r_].x_end; }
  /// Offset, in values, from node (x, y) to the cursor's line, the same in every direction.
  std::ptrdiff_t offset(int x, int y, int stride) const {
    return static_cast<std::ptrdiff_t>(runs_[r_].y - y) * stride + (x_ - x);
  }
  [[gnu::always_inline]] void advance() {
    if (!valid()) return;
    x_ += line_;
    if (x_ < runs_[r_].x_end) return;
    if (++r_ < static_cast<int>(runs_.size())) x_ = runs_[r_].x_begin / line_ * line_;
  }

 private:
  const std::vector<FluidRun>& runs_;
  int r_, line_, x_ = 0;
};

// Forced inline (with the operators' collide, the health sums and PrefetchCursor::advance):
// GCC kept them out of line in the kernel (a call per line and per partial line). Inlined,
// 4096² double BGK on 2 threads went from 304 to 416–426 MLUPS, measured with the two binaries
// alternating in one session (bench_lbm_kernel). Results are bitwise unchanged: in ISO mode
// (-std=c++20) GCC does not contract floating-point operations, so inlining changes no rounding.
/// One cache line of nodes x … x + 64/sizeof(T) − 1 (x a multiple of that, so every store is a
/// whole aligned line): gathered into vector registers, collided lane by lane, rounded and
/// written straight from the registers (non-temporal or ordinary).
template <bool NonTemporal, class T, class Op, class Rounding>
[[gnu::always_inline]] inline void update_line(const RowPointers<T>& row, int x, std::ptrdiff_t prefetch,
                                               std::uint64_t key, const Op& op, const Rounding& rounding,
                                               HealthPartial<simd::Vec<typename Op::value_type>>& health) {
  using C = typename Op::value_type;
  using V = simd::Vec<C>;
#if defined(__AVX512F__)
  // `prefetch`: offset to the line kPrefetchLines fluid lines ahead (PrefetchCursor).
#pragma GCC unroll 9
  for (int i = 0; i < d2q9::Q; ++i)
    _mm_prefetch(reinterpret_cast<const char*>(row.from[i] + x + prefetch), _MM_HINT_T0);
#else
  (void)prefetch;
#endif
  if constexpr (sizeof(T) == sizeof(C)) {
    V g[d2q9::Q];
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i) g[i] = simd::load<C>(row.from[i] + x);
    health.add(op.collide(g));
    const auto state = rounding.template node_state<V::lanes>(key);
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i)
      simd::store_line<NonTemporal>(row.to[i] + x, rounding.template store<T>(g[i], state, i));
  } else {  // float storage, double arithmetic: two vectors of 8 nodes make one line of 16 floats
    V lo[d2q9::Q], hi[d2q9::Q];
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i) {
      lo[i] = simd::load<C>(row.from[i] + x);
      hi[i] = simd::load<C>(row.from[i] + x + V::lanes);
    }
    health.add(op.collide(lo));
    health.add(op.collide(hi));
    const auto state_lo = rounding.template node_state<V::lanes>(key);
    const auto state_hi = rounding.template node_state<V::lanes>(key + V::lanes);
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i) {
      const simd::f32x8 a = rounding.template store<T>(lo[i], state_lo, i);
      const simd::f32x8 b = rounding.template store<T>(hi[i], state_hi, i);
      simd::store_line<NonTemporal>(row.to[i] + x, simd::concat(a, b));
    }
  }
}

/// The nodes of `mask` (bit j: node x + j) of the aligned line at x, through update_line's
/// vector code: the other lanes are loaded as 0 and not stored. A fluid run that starts or
/// ends inside a line (a body's surface) costs one line here, not one vector collision per node
/// (collide_node): the lanes are independent, so every node gets collide_node's value bit for bit.
template <class T, class Op, class Rounding>
[[gnu::always_inline]] inline void update_partial_line(
    const RowPointers<T>& row, int x, unsigned mask, std::ptrdiff_t prefetch, std::uint64_t key, const Op& op,
    const Rounding& rounding, HealthPartial<simd::Vec<typename Op::value_type>>& health) {
  using C = typename Op::value_type;
  using V = simd::Vec<C>;
#if defined(__AVX512F__)
#pragma GCC unroll 9
  for (int i = 0; i < d2q9::Q; ++i)
    _mm_prefetch(reinterpret_cast<const char*>(row.from[i] + x + prefetch), _MM_HINT_T0);
#else
  (void)prefetch;
#endif
  if constexpr (sizeof(T) == sizeof(C)) {
    V g[d2q9::Q];
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i) g[i] = simd::load_masked<C>(row.from[i] + x, mask);
    health.add_masked(op.collide(g), mask);
    const auto state = rounding.template node_state<V::lanes>(key);
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i)
      simd::store_masked(row.to[i] + x, rounding.template store<T>(g[i], state, i), mask);
  } else {
    const unsigned mlo = mask & 0xFFu, mhi = mask >> V::lanes;
    V lo[d2q9::Q], hi[d2q9::Q];
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i) {
      lo[i] = simd::load_masked<C>(row.from[i] + x, mlo);
      hi[i] = simd::load_masked<C>(row.from[i] + x + V::lanes, mhi);
    }
    health.add_masked(op.collide(lo), mlo);
    health.add_masked(op.collide(hi), mhi);
    const auto state_lo = rounding.template node_state<V::lanes>(key);
    const auto state_hi = rounding.template node_state<V::lanes>(key + V::lanes);
#pragma GCC unroll 9
    for (int i = 0; i < d2q9::Q; ++i) {
      const simd::f32x8 a = rounding.template store<T>(lo[i], state_lo, i);
      const simd::f32x8 b = rounding.template store<T>(hi[i], state_hi, i);
      simd::store_masked(row.to[i] + x, simd::concat(a, b), mask);
    }
  }
}

}  // namespace detail

/// The plain reference kernel: every interior node in row-major order, serial, a flag test per
/// node (flags: 0 fluid, 1 solid, 2 Zou–He; index x + 1 + (nx + 2)(y + 1)), gather, optional
/// Zou–He (`zou_he(x, y, g)`), collide, store. Deliberately unoptimised: it is what the fast
/// kernel is tested against. Returns the step's health reduction (lattice/step_health.hpp).
template <class T, class Op, class ZouHe, class Rounding>
StepHealth stream_collide_reference(const Populations<T>& src, Populations<T>& dst,
                                    const std::vector<std::uint8_t>& flags, const Op& op, const ZouHe& zou_he,
                                    const Rounding& rounding) {
  const int nx = src.nx(), ny = src.ny();
  HealthPartial<typename Op::value_type> health;
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const std::uint8_t flag =
          flags[static_cast<std::size_t>(x + 1) + static_cast<std::size_t>(nx + 2) * (y + 1)];
      if (flag == 1) continue;
      typename Op::value_type g[d2q9::Q];
      for (int i = 0; i < d2q9::Q; ++i) g[i] = src.at(i, src.index(x - d2q9::ex[i], y - d2q9::ey[i]));
      if (flag == 2) zou_he(x, y, g);
      health.add(collide_node(op, g));
      const std::size_t n = dst.index(x, y);
      const auto state =
          rounding.template node_state<1>(std::uint64_t(x) + std::uint64_t(nx) * std::uint64_t(y));
      for (int i = 0; i < d2q9::Q; ++i) dst.at(i, n) = rounding.template store<T>(g[i], state, i);
    }
  }
  StepHealth out;
  out.fold(health);
  return out;
}

/// One node through the same gather–collide–store sequence (used for Zou–He nodes by the fast
/// path, so both paths run identical arithmetic there), folded into `health`.
template <class T, class Op, class ZouHe, class Rounding>
inline void stream_collide_node(const Populations<T>& src, Populations<T>& dst, int x, int y, const Op& op,
                                const ZouHe& zou_he, const Rounding& rounding,
                                HealthPartial<typename Op::value_type>& health) {
  typename Op::value_type g[d2q9::Q];
#pragma GCC unroll 9
  for (int i = 0; i < d2q9::Q; ++i) g[i] = src.at(i, src.index(x - d2q9::ex[i], y - d2q9::ey[i]));
  zou_he(x, y, g);
  health.add(collide_node(op, g));
  const std::size_t n = dst.index(x, y);
  const auto state =
      rounding.template node_state<1>(std::uint64_t(x) + std::uint64_t(src.nx()) * std::uint64_t(y));
#pragma GCC unroll 9
  for (int i = 0; i < d2q9::Q; ++i) dst.at(i, n) = rounding.template store<T>(g[i], state, i);
}

/// The fast fused kernel over fluid runs, OpenMP-parallel over rows (static schedule; each
/// node's arithmetic does not depend on the thread, so any thread count gives the same result
/// bit for bit). `row_runs[y] .. row_runs[y + 1]` index the runs of row y. A run is cut into
/// whole cache lines of the destination (update_line, vector registers, stored straight from
/// the registers) and at most one partial line at each end (update_partial_line, masked, one
/// per line whatever the runs in it).
/// NonTemporal = true: non-temporal stores for the lines. `parallel` = false runs on the calling
/// thread (small lattices, where a fork-join costs more than the update). `before_row(y)` runs
/// on the thread that updates row y, just before it (the Fluid copies the bounce-back links of
/// the row there, boundary/bounce_back.hpp). Returns the step's health reduction
/// (lattice/step_health.hpp): each thread folds its nodes in registers and merges its partial
/// once, at the end (max and min are exact, so they do not depend on the thread count).
template <bool NonTemporal, bool PrefetchDestination = false, class T, class Op, class Rounding,
          class BeforeRow = void (*)(int)>
StepHealth stream_collide_fast(
    const Populations<T>& src, Populations<T>& dst, const std::vector<FluidRun>& runs,
    const std::vector<int>& row_runs, const Op& op, const Rounding& rounding, bool parallel = true,
    const BeforeRow& before_row = [](int) {}) {
  constexpr int kLine = Populations<T>::kAlign;  // nodes per 64-byte line; x = 0 starts a line
  static_assert(kLine % simd::Vec<typename Op::value_type>::lanes == 0);
  const int ny = src.ny(), stride = src.stride();
  const std::uint64_t nx = static_cast<std::uint64_t>(src.nx());
  StepHealth health;
#pragma omp parallel if (parallel)
  {
    HealthPartial<simd::Vec<typename Op::value_type>> lines;
#pragma omp for schedule(static)
    for (int y = 0; y < ny; ++y) {
      before_row(y);
      if (row_runs[y] == row_runs[y + 1]) continue;
      const detail::RowPointers<T> row(src, dst, y);
      const std::uint64_t row_key = nx * static_cast<std::uint64_t>(y);
      detail::PrefetchCursor ahead(runs, row_runs[y], kLine);
      // The partial lines (a run's ends) gather the nodes of every run in them (the tail of
      // one run and the head of the next share the line between them), done as one line.
      int pending = -1;
      unsigned mask = 0;
      std::ptrdiff_t pending_prefetch = 0;
      // Forced inline (GCC's attribute form for a lambda): out of line, this lambda was a call per
      // partial line, 10–16 % of the sand scene's coupled-step samples.
      auto flush = [&]() __attribute__((always_inline)) {
        if (pending >= 0)
          detail::update_partial_line(row, pending, mask, pending_prefetch, row_key + pending, op, rounding,
                                      lines);
        pending = -1;
        mask = 0;
      };
      // The destination lines of a partial line ahead, for writing: its masked stores read them
      // first (a full line's non-temporal stores do not).
      // Only where runs end inside rows (PrefetchDestination, picked by the caller): the test per
      // line cost 6 % of an all-fluid 4096² lattice (bench_lbm_kernel, 1 thread).
      auto prefetch_destination = [&](int x, std::ptrdiff_t offset) __attribute__((always_inline)) {
        if (!PrefetchDestination || !ahead.valid() || !ahead.partial()) return;
        for (int i = 0; i < d2q9::Q; ++i) __builtin_prefetch(row.to[i] + x + offset, 1, 3);
      };
      auto partial = [&](int x0, int x1) __attribute__((always_inline)) {  // nodes x0 .. x1 − 1 of a line
        const int line = x0 / kLine * kLine;
        if (line != pending) {
          flush();
          pending = line;
          pending_prefetch = ahead.valid() ? ahead.offset(line, y, stride) : 0;
          prefetch_destination(line, pending_prefetch);
        }
        mask |= ((1u << (x1 - x0)) - 1u) << (x0 - line);
        ahead.advance();
      };
      for (int r = row_runs[y]; r < row_runs[y + 1]; ++r) {
        const FluidRun run = runs[r];
        int x = run.x_begin;
        const int first_line = std::min(run.x_end, (x + kLine - 1) / kLine * kLine);
        if (x < first_line) partial(x, first_line), x = first_line;
        for (; x + kLine <= run.x_end; x += kLine) {
          const std::ptrdiff_t offset = ahead.valid() ? ahead.offset(x, y, stride) : 0;
          prefetch_destination(x, offset);
          detail::update_line<NonTemporal>(row, x, offset, row_key + x, op, rounding, lines);
          ahead.advance();
        }
        if (x < run.x_end) partial(x, run.x_end);
      }
      flush();
    }
    if constexpr (NonTemporal) detail::store_fence();
    StepHealth mine;
    mine.fold(lines);
#pragma omp critical(lbdem_step_health)
    health.merge(mine);
  }
  return health;
}

}  // namespace lbdem::lbm
