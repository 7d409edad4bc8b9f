#pragma once
// The stream–collide kernels (pull form): a node gathers f_i(x, t+1) = f̃_i(x − e_i, t) from
// its neighbours (streaming), collides, and stores f̃(x, t+1) at its own place in the second
// lattice. Boundary values have been written into halo and solid slots beforehand
// (lattice/fluid.hpp), so both kernels are branch-free over fluid nodes.
//
// Memory traffic per update (SPEC.md §5): 9 reads + 9 writes = 144 B (double) / 72 B (float).
// Ordinary stores add a write-allocate read of every destination line (216 B / 108 B); the fast
// kernel avoids it by computing a chunk of a row into an L1-resident buffer and writing the
// buffer out with AVX-512 non-temporal stores, which bypass the cache. On lattices that fit in
// the last-level cache ordinary stores are faster, so that is a run-time choice.
#include <algorithm>
#include <bit>
#include <type_traits>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "lbdem/lattice/d2q9.hpp"
#include "lbdem/lattice/populations.hpp"

namespace lbdem::lbm {

/// Consecutive fluid nodes [x_begin, x_end) of row y: the unit of work of the fast kernel.
struct FluidRun {
  int y, x_begin, x_end;
};

/// Nodes per chunk of the fast kernel: 9 × 256 values stay in L1 (18 KiB in double).
inline constexpr int kKernelChunk = 256;

/// Storage rounding: how a population computed in the arithmetic precision C is written in the
/// storage precision T. A rounding may carry per-node state (for stochastic rounding, a random
/// stream): `node_state(key)` starts it from the node's key x + nx·y, `store` advances it once
/// per direction, in direction order.
struct RoundToNearest {
  inline std::uint32_t node_state(std::uint32_t /*key*/) const { return 0; }
  template <class T, class C>
  inline T store(C value, std::uint32_t& /*state*/) const {
    return T(value);
  }
};

/// Stochastic rounding of double arithmetic into float storage: the value goes to one of its two
/// float neighbours with probabilities that make the rounding unbiased (E[stored] = value).
/// Round-to-nearest makes the same rounding error every step once the flow is steady, so the
/// errors add up coherently over the diffusive time N²/ν and act like a spurious body force of
/// relative size ε_float·|f|/|F| (4e-4 of the Poiseuille profile at N = 64); unbiased rounding
/// turns that into a random walk (3e-7). The random numbers are a hash of the node and a
/// per-step seed, then a xorshift per direction: runs stay bitwise reproducible and
/// independent of the thread count.
struct StochasticRounding {
  std::uint32_t seed;
  inline std::uint32_t node_state(std::uint32_t key) const {
    std::uint32_t h = (key * 0x9E3779B1u) ^ seed;  // murmur3 finaliser
    h ^= h >> 16;
    h *= 0x85EBCA6Bu;
    h ^= h >> 13;
    h *= 0xC2B2AE35u;
    h ^= h >> 16;
    return h | 1u;  // xorshift needs a non-zero state
  }
  template <class T, class C>
  inline T store(C value, std::uint32_t& state) const {
    static_assert(std::is_same_v<T, float> && std::is_same_v<C, double>);
    state ^= state << 13;  // xorshift32 (Marsaglia 2003)
    state ^= state >> 17;
    state ^= state << 5;
    const double dither = double(state >> 8) * (1.0 / 16777216.0) - 0.5;  // uniform in [−½, ½)
    // Spacing of floats at the value: 2^(e − 23) for a normal float of exponent e
    // (branch-free so that the loop vectorises; below 2^-103 the spacing used is 2^-126).
    const std::uint32_t exponent_bits = std::bit_cast<std::uint32_t>(float(value)) & 0x7F800000u;
    const float spacing = std::bit_cast<float>(std::max(exponent_bits, 24u << 23) - (23u << 23));
    // value + dither·spacing rounded to nearest lands on the upper neighbour with probability
    // equal to the value's fractional distance from the lower one.
    return float(value + dither * double(spacing));
  }
};

namespace detail {

/// Copies n values from an L1 buffer to dst, with non-temporal stores for whole aligned lines.
template <class T>
inline void stream_out(T* dst, const T* src, int n) {
#if defined(__AVX512F__)
  int k = 0;
  while (k < n && (reinterpret_cast<std::uintptr_t>(dst + k) & 63u) != 0) {
    dst[k] = src[k];
    ++k;
  }
  constexpr int kLine = 64 / static_cast<int>(sizeof(T));
  for (; k + kLine <= n; k += kLine) {
    if constexpr (sizeof(T) == 8) {
      _mm512_stream_pd(reinterpret_cast<double*>(dst + k), _mm512_loadu_pd(reinterpret_cast<const double*>(src + k)));
    } else {
      _mm512_stream_ps(reinterpret_cast<float*>(dst + k), _mm512_loadu_ps(reinterpret_cast<const float*>(src + k)));
    }
  }
  for (; k < n; ++k) dst[k] = src[k];
#else
  std::copy(src, src + n, dst);
#endif
}

inline void store_fence() {
#if defined(__AVX512F__)
  _mm_sfence();  // non-temporal stores are weakly ordered: publish them before the barrier
#endif
}

}  // namespace detail

/// The plain reference kernel: every interior node in row-major order, serial, a flag test per
/// node (flags: 0 fluid, 1 solid, 2 Zou–He; index x + 1 + (nx + 2)(y + 1)), gather, optional
/// Zou–He (`zou_he(x, y, g)`), collide, store. Deliberately unoptimised: it is what the fast
/// kernel is tested against.
template <class T, class Op, class ZouHe, class Rounding>
void stream_collide_reference(const Populations<T>& src, Populations<T>& dst, const std::vector<std::uint8_t>& flags,
                              const Op& op, const ZouHe& zou_he, const Rounding& rounding) {
  const int nx = src.nx(), ny = src.ny();
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const std::uint8_t flag = flags[static_cast<std::size_t>(x + 1) + static_cast<std::size_t>(nx + 2) * (y + 1)];
      if (flag == 1) continue;
      typename Op::value_type g[d2q9::Q];
#pragma GCC unroll 9
      for (int i = 0; i < d2q9::Q; ++i) g[i] = src.at(i, src.index(x - d2q9::ex[i], y - d2q9::ey[i]));
      if (flag == 2) zou_he(x, y, g);
      op.collide(g);
      const std::size_t n = dst.index(x, y);
      std::uint32_t state = rounding.node_state(static_cast<std::uint32_t>(x + nx * y));
#pragma GCC unroll 9
      for (int i = 0; i < d2q9::Q; ++i) dst.at(i, n) = rounding.template store<T>(g[i], state);
    }
  }
}

/// One node through the same gather–collide–store sequence (used for Zou–He nodes by the fast
/// path, so both paths run identical arithmetic there).
template <class T, class Op, class ZouHe, class Rounding>
inline void stream_collide_node(const Populations<T>& src, Populations<T>& dst, int x, int y, const Op& op,
                                const ZouHe& zou_he, const Rounding& rounding) {
  typename Op::value_type g[d2q9::Q];
#pragma GCC unroll 9
  for (int i = 0; i < d2q9::Q; ++i) g[i] = src.at(i, src.index(x - d2q9::ex[i], y - d2q9::ey[i]));
  zou_he(x, y, g);
  op.collide(g);
  const std::size_t n = dst.index(x, y);
  std::uint32_t state = rounding.node_state(static_cast<std::uint32_t>(x + src.nx() * y));
#pragma GCC unroll 9
  for (int i = 0; i < d2q9::Q; ++i) dst.at(i, n) = rounding.template store<T>(g[i], state);
}

/// The fast fused kernel over fluid runs, OpenMP-parallel over rows (static schedule: the same
/// thread count gives the same result bit for bit; each node's arithmetic does not depend on
/// the thread anyway). `row_runs[y] .. row_runs[y + 1]` index the runs of row y.
/// Streaming = true: chunk into an L1 buffer, then non-temporal stores. `parallel` = false runs
/// on the calling thread (small lattices, where a fork-join costs more than the update).
template <bool Streaming, class T, class Op, class Rounding>
void stream_collide_fast(const Populations<T>& src, Populations<T>& dst, const std::vector<FluidRun>& runs,
                         const std::vector<int>& row_runs, const Op& op, const Rounding& rounding,
                         bool parallel = true) {
  using C = typename Op::value_type;  // arithmetic precision
  const int ny = src.ny(), nx = src.nx();
#pragma omp parallel if (parallel)
  {
    alignas(64) T buffer[d2q9::Q][Streaming ? kKernelChunk : 1];
#pragma omp for schedule(static)
    for (int y = 0; y < ny; ++y) {
      for (int r = row_runs[y]; r < row_runs[y + 1]; ++r) {
        const FluidRun run = runs[r];
        for (int x0 = run.x_begin; x0 < run.x_end; x0 += kKernelChunk) {
          const int n = std::min(kKernelChunk, run.x_end - x0);
          const T* from[d2q9::Q];
          T* to[d2q9::Q];
#pragma GCC unroll 9
          for (int i = 0; i < d2q9::Q; ++i) {
            from[i] = src.dir(i) + src.index(x0 - d2q9::ex[i], y - d2q9::ey[i]);
            to[i] = Streaming ? buffer[i] : dst.dir(i) + dst.index(x0, y);
          }
#pragma omp simd
          for (int k = 0; k < n; ++k) {
            C g[d2q9::Q];
#pragma GCC unroll 9
            for (int i = 0; i < d2q9::Q; ++i) g[i] = C(from[i][k]);
            op.collide(g);
            std::uint32_t state = rounding.node_state(static_cast<std::uint32_t>(x0 + k + nx * y));
#pragma GCC unroll 9
            for (int i = 0; i < d2q9::Q; ++i) to[i][k] = rounding.template store<T>(g[i], state);
          }
          if constexpr (Streaming) {
            for (int i = 0; i < d2q9::Q; ++i) detail::stream_out(dst.dir(i) + dst.index(x0, y), buffer[i], n);
          }
        }
      }
    }
    if constexpr (Streaming) detail::store_fence();
  }
}

}  // namespace lbdem::lbm
