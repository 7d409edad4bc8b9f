// D2Q9 stream–collide kernel throughput against the memory roofline (SPEC.md §5, issue 3).
//
// Roofline: the fastest copy this binary can do with the same thread count — ordinary stores
// and AVX-512 non-temporal stores, the faster of the two — divided by the bytes one lattice
// update must move: 9 reads + 9 writes = 144 B (double) / 72 B (float). A copy moves 8 B read +
// 8 B written per double, so copy bandwidth is counted as (read + written) bytes per second,
// the same way the update's 144 B are.
//
// The copy is measured again right before every kernel run (best of 3), so the fraction compares
// kernel and copy under the same conditions.
// Counters per kernel run: MLUPS (fluid node updates per µs), bytes_per_second (MLUPS × bytes
// per update), roofline_fraction (MLUPS / roofline MLUPS), roofline_mlups.
// The 50 %-solid lattice is a checkerboard of 64 × 64 solid squares: its MLUPS count fluid
// nodes only, and its cost is compared per step with the all-fluid lattice (issue 3: ≤ 60 %).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "lbdem/lattice/fluid.hpp"

namespace {

using lbdem::CollisionOperator;
using lbdem::Precision;
using lbdem::lbm::Fluid;
using lbdem::lbm::FluidParams;

// ------------------------------------------------------------------ the copy roofline
struct CopyBandwidth {
  double ordinary = 0.0, nontemporal = 0.0;  // bytes (read + written) per second
  double best() const { return std::max(ordinary, nontemporal); }
};

/// Best of several copies of a 256 MiB array (far beyond the last-level cache) on `threads`.
CopyBandwidth measure_copy(int threads, int repetitions = 5) {
  const std::size_t n = std::size_t(1) << 25;  // doubles: 256 MiB per array
  auto* src = static_cast<double*>(std::aligned_alloc(64, n * sizeof(double)));
  auto* dst = static_cast<double*>(std::aligned_alloc(64, n * sizeof(double)));
  omp_set_num_threads(threads);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) src[i] = 1.0 + double(i & 7), dst[i] = 0.0;
  CopyBandwidth bw;
  for (int rep = 0; rep < repetitions; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) dst[i] = src[i];
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bw.ordinary = std::max(bw.ordinary, 2.0 * n * sizeof(double) / s);
#if defined(__AVX512F__)
    t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; i += 8) _mm512_stream_pd(dst + i, _mm512_load_pd(src + i));
    _mm_sfence();
    s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bw.nontemporal = std::max(bw.nontemporal, 2.0 * n * sizeof(double) / s);
#endif
    benchmark::DoNotOptimize(dst[n / 2]);
  }
  std::free(src);
  std::free(dst);
  return bw;
}

const CopyBandwidth& copy_bandwidth(int threads) {
  static std::map<int, CopyBandwidth> cache;
  auto it = cache.find(threads);
  if (it == cache.end()) it = cache.emplace(threads, measure_copy(threads)).first;
  return it->second;
}

double bytes_per_update(Precision p) { return p == Precision::Double ? 144.0 : 72.0; }

void BM_Copy(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    // The measurement itself runs once per thread count (cached); report it as counters.
    benchmark::DoNotOptimize(copy_bandwidth(threads).best());
  }
  const CopyBandwidth& bw = copy_bandwidth(threads);
  state.counters["ordinary_bytes_per_second"] = bw.ordinary;
  state.counters["nontemporal_bytes_per_second"] = bw.nontemporal;
  state.counters["roofline_mlups_double"] = bw.best() / 144.0 / 1e6;
  state.counters["roofline_mlups_float"] = bw.best() / 72.0 / 1e6;
}

// ------------------------------------------------------------------ the kernel
/// args: lattice side n, threads, precision (0 double; 1 float with stochastic rounding and
/// double arithmetic, the default float path; 2 float with float arithmetic and round-to-nearest),
/// operator (0 BGK, 1 TRT), solid (0 all fluid, 1 50 % solid checkerboard).
void BM_LbmKernel(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const Precision precision = state.range(2) == 0 ? Precision::Double : Precision::Float;
  const CollisionOperator op = state.range(3) == 0 ? CollisionOperator::BGK : CollisionOperator::TRT;
  const bool half_solid = state.range(4) != 0;
  // The roofline is measured again right before each run: the machine's two cores are shared,
  // and a fraction of a roofline measured minutes earlier under another load means nothing.
  const double roofline_mlups = measure_copy(threads, 3).best() / bytes_per_update(precision) / 1e6;

  omp_set_num_threads(threads);
  FluidParams p;
  p.nx = n;
  p.ny = n;
  p.tau = 0.8;
  p.collision = op;
  p.precision = precision;
  p.float_rounding = state.range(2) == 2 ? FluidParams::FloatRounding::Nearest : FluidParams::FloatRounding::Stochastic;
  p.body_force = {1e-6, 0.0};
  p.initial_velocity = {0.01, 0.005};
  Fluid fluid(p);
  if (half_solid)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (((x / 64) + (y / 64)) % 2 == 0) fluid.set_solid(x, y, true);
  fluid.step();  // builds the run and link lists, first touch of both lattices
  fluid.step();
  for (auto _ : state) fluid.step();
  fluid.check_health(fluid.steps());

  const double updates = double(fluid.fluid_node_count()) * double(state.iterations());
  state.counters["MLUPS"] = benchmark::Counter(updates / 1e6, benchmark::Counter::kIsRate);
  state.counters["bytes_per_second"] = benchmark::Counter(updates * bytes_per_update(precision), benchmark::Counter::kIsRate);
  state.counters["roofline_mlups"] = roofline_mlups;
  // roofline_fraction is filled in from the rate after the run (Counter rates are per second).
  state.counters["roofline_fraction"] =
      benchmark::Counter(updates / 1e6 / roofline_mlups, benchmark::Counter::kIsRate);
  state.SetLabel(std::string(state.range(2) == 0 ? "double" : state.range(2) == 1 ? "float" : "float-nearest") + " " +
                 (op == CollisionOperator::BGK ? "BGK" : "TRT") + (half_solid ? " 50%-solid" : ""));
}

/// Fixed iterations per size (about 60–170 million node updates each) so that Google Benchmark
/// does not re-create a 2.4 GB lattice to calibrate its iteration count.
void kernel_args(benchmark::internal::Benchmark* b, int n, bool with_solid) {
  for (int threads : {1, 2})
    for (int precision : {0, 1, 2})
      for (int op : {0, 1}) {
        b->Args({n, threads, precision, op, 0});
        if (with_solid) b->Args({n, threads, precision, op, 1});
      }
}

}  // namespace

BENCHMARK(BM_Copy)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime();
#define LBDEM_KERNEL_BENCHMARK(n, iterations, with_solid)                                    \
  BENCHMARK(BM_LbmKernel)                                                                   \
      ->Apply([](benchmark::internal::Benchmark* b) { kernel_args(b, n, with_solid); })     \
      ->ArgNames({"n", "threads", "float", "trt", "solid"})                                 \
      ->Iterations(iterations)                                                              \
      ->Repetitions(3)                                                                      \
      ->UseRealTime()                                                                       \
      ->Unit(benchmark::kMillisecond)
LBDEM_KERNEL_BENCHMARK(256, 1000, false);
LBDEM_KERNEL_BENCHMARK(1024, 100, false);
LBDEM_KERNEL_BENCHMARK(4096, 10, true);

BENCHMARK_MAIN();
