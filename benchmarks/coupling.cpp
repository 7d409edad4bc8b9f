// The coupled step's phases (issue 11 target 1): a packing of discs, thrown and spinning, in a
// closed 512 × 512 box, at 16, 32 and 64 δx per grain diameter (grains 1.25 d apart), on the
// scene loader and Simulation as `lbdem run`. Counters, ms per LBM step from the Simulation's
// phase timers: fluid_ms, mapping_ms (bodies → solid nodes, events, links and their
// velocities), forces_ms (momentum exchange into the DEM loads), dem_ms, links (the boundary links of the
// last step, what the link passes of mapping, fluid and forces run over), fluid_only_ms (the same
// lattice without particles, run in the same benchmark), and coupling_overhead_ratio =
// (mapping + forces) / fluid_only, the target of ≤ 0.1, and fluid_over_fluid_only, the target
// of ≤ 1 (ci/perf_page.py renders them). BM_CoupledStepScheme: the same packing with ladd_shell
// and psm. BM_CoupledScene: the same counters for shipped scenes. BM_SceneThreads: each shipped
// scene on 1 against 2 threads (issue 11 target 3). What the mapping had to do: changed_per_step
// (nodes covered + uncovered per step), quiet_steps (the fraction of steps with none, whose link
// owners are kept), fluid_fraction (the fluid nodes over the lattice's: the fluid phase updates
// those, fluid-only the whole lattice).
#include <benchmark/benchmark.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/simulation.hpp"

namespace {

using nlohmann::json;
constexpr int kN = 512;
constexpr double kDx = 1e-4;

json scene(int diameter, bool particles) {
  json walls = {{"type", "bounce_back"}};
  json j = {{"schema_version", 1},
            {"name", "bench_coupling"},
            {"domain", {{"size", {kN * kDx, kN * kDx}}}},
            {"fluid",
             {{"density", 1000.0},
              {"viscosity", 1e-6},
              {"dx", kDx},
              {"tau", 0.8},
              {"collision", {{"operator", "bgk"}}},
              {"expected_max_velocity", 0.004},
              {"boundaries", {{"x_min", walls}, {"x_max", walls}, {"y_min", walls}, {"y_max", walls}}}}},
            {"stop", {{"steps", 1}}}};
  if (!particles) return j;
  json list = json::array();
  const double pitch = 1.25 * diameter;
  const int per_side = int((kN - diameter) / pitch);
  int k = 0;
  for (int row = 0; row < per_side; ++row)
    for (int col = 0; col < per_side; ++col, ++k) {
      const double x = (0.5 * diameter + 0.125 * diameter + col * pitch) * kDx;
      const double y = (0.5 * diameter + 0.125 * diameter + row * pitch) * kDx;
      // Deterministic velocities of ≈ 0.01–0.02 δx per step and spins, so that every grain
      // covers and uncovers nodes each step.
      list.push_back({{"material", "grain"},
                      {"position", {x, y}},
                      {"radius", 0.5 * diameter * kDx},
                      {"velocity", {0.0015 * std::sin(1.3 * k), 0.0015 * std::cos(0.7 * k)}},
                      {"angular_velocity", 2.0 * std::sin(2.1 * k)}});
    }
  j["solids"] = {{"materials", {{"grain", {{"density", 2000.0}, {"kn", 10.0}, {"damping_ratio", 0.1}}}}},
                 {"particles", list},
                 {"substeps", 1}};
  return j;
}

/// Steps `sim` while the benchmark runs, each step followed by one of `fluid_only` (outside the
/// benchmark's own time), and sets the counters. Alternating step by step, both see the same
/// load on a shared machine, so that their ratios hold when the absolute times do not.
void run_pair(benchmark::State& state, lbdem::Simulation& sim, lbdem::Simulation& fluid_only) {
  // Warm-up, not part of the steady cost: the first step (the constructor's map of every node)
  // and the first incremental maps.
  for (int k = 0; k < 3; ++k) sim.step(), fluid_only.step();
  const lbdem::Timers t0 = sim.timers(), f0 = fluid_only.timers();
  long steps = 0;
  long changed = 0, quiet = 0;
  for (auto _ : state) {
    sim.step();
    ++steps;
    if (sim.coupler()) {
      const long c = sim.coupler()->covered_last_map() + sim.coupler()->uncovered_last_map();
      changed += c;
      quiet += c == 0;
    }
    state.PauseTiming();
    fluid_only.step();
    state.ResumeTiming();
  }
  const lbdem::Timers& t = sim.timers();
  const double per = 1e3 / double(steps);
  const double fluid = (t.fluid - t0.fluid) * per, mapping = (t.mapping - t0.mapping) * per;
  const double forces = (t.hydrodynamics - t0.hydrodynamics) * per, dem = (t.dem - t0.dem) * per;
  const double only = (fluid_only.timers().fluid - f0.fluid) * per;
  state.counters["changed_per_step"] = double(changed) / double(steps);
  state.counters["quiet_steps"] = double(quiet) / double(steps);
  state.counters["fluid_ms"] = fluid;
  state.counters["mapping_ms"] = mapping;
  state.counters["forces_ms"] = forces;
  state.counters["dem_ms"] = dem;
  state.counters["fluid_only_ms"] = only;
  state.counters["coupling_overhead_ratio"] = only > 0 ? (mapping + forces) / only : 0.0;
  state.counters["grains"] = double(sim.dem()->size());
  state.counters["links"] = double(sim.fluid()->boundary_links().size());  // of the last step
  // The fluid nodes over the lattice's: what the fluid phase updates against what fluid-only does.
  state.counters["fluid_fraction"] =
      double(sim.fluid()->fluid_nodes()) / (double(sim.fluid()->nx()) * double(sim.fluid()->ny()));
  state.counters["fluid_over_fluid_only"] = only > 0 ? fluid / only : 0.0;
}

void BM_CoupledStep(benchmark::State& state) {
  const int d = int(state.range(0));
  lbdem::Simulation sim(lbdem::load_scene_json(scene(d, true)));
  lbdem::Simulation fluid_only(lbdem::load_scene_json(scene(d, false)));
  run_pair(state, sim, fluid_only);
}

// The same packing with another coupling scheme (range(1): 0 ladd_shell, 1 psm): ladd_shell
// streams and collides every node (the discs' interior fluid is kept) and exchanges on the
// shell links of both sides before the kernel; psm collides the overlapped nodes a second time.
const char* const kSchemes[] = {"ladd_shell", "psm"};

void BM_CoupledStepScheme(benchmark::State& state) {
  const int d = int(state.range(0));
  state.SetLabel(kSchemes[state.range(1)]);
  json j = scene(d, true);
  j["coupling"] = {{"scheme", kSchemes[state.range(1)]}};
  lbdem::Simulation sim(lbdem::load_scene_json(j));
  lbdem::Simulation fluid_only(lbdem::load_scene_json(scene(d, false)));
  run_pair(state, sim, fluid_only);
}

// The shipped scenes of the measurements, from their start: the settling disc of Feng
// et al. (1600 × 160), the drafting–kissing–tumbling pair (800 × 200) and the sand-production
// sample at the paper's resolution (1356 × 1396, 480 bonded grains of 64.5 δx before the
// excavation); fluid_only is the same scene without its solids. The sand scene starts with a
// frozen fluid (its coupled steps come after the consolidation, beyond what a benchmark runs),
// so here its loading programme is dropped: the packing as generated, bonded, coupled from
// the first step under the scene's pressure gradient, the grains almost at rest (a lower bound
// of the mapping's cost during the loading, where the grains creep; the moving packing above
// is the upper one).
// Paths under the source tree, without .json. kScenes[4], for BM_SceneThreads only: the DEM-only
// biaxial sample of 600 bonded discs (20 × 30), whose 2-thread run once took 2.6× as long as its
// 1-thread run (issue 11).
const char* const kScenes[] = {"scenes/settling_feng1994", "scenes/dkt_paper", "scenes/sand_production",
                               "scenes/poiseuille", "verification/biaxial/scenes/biaxial_039"};

/// The label of a kScenes entry: its file name.
std::string scene_label(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

/// Shipped scene `path` as BM_CoupledScene runs it: resolved, its loading programme dropped,
/// bonded from the start.
json shipped_scene(const std::string& path) {
  const std::string file = std::string(LBDEM_SOURCE_DIR) + "/" + path + ".json";
  json coupled = lbdem::resolved_scene_json(lbdem::load_scene_file(file));
  coupled.erase("loading");
  if (coupled.contains("bonds")) {  // bonded from the start
    coupled["bonds"]["install"] = "at_start";
    coupled["bonds"].erase("after_stage");
  }
  coupled["stop"] = {{"steps", 1}};
  return coupled;
}

void BM_CoupledScene(benchmark::State& state) {
  state.SetLabel(scene_label(kScenes[state.range(0)]));
  const json coupled = shipped_scene(kScenes[state.range(0)]);
  lbdem::Simulation sim(lbdem::load_scene_json(coupled));
  json j = coupled;
  for (const char* key : {"solids", "coupling", "bonds"}) j.erase(key);
  lbdem::Simulation fluid_only(lbdem::load_scene_json(j));
  run_pair(state, sim, fluid_only);
}

// Issue 11 target 3, threads never slow a scene down: every shipped scene (as BM_CoupledScene
// runs it; poiseuille as it is) stepped on 1 and on 2 threads, alternating step by step on two
// copies of it (the states stay equal: no result depends on the thread count), so that both see
// the same load. Counters: ms per step on each, and two_over_one = the 1-thread time over the
// 2-thread time (the target is ≥ 0.95).
void BM_SceneThreads(benchmark::State& state) {
  state.SetLabel(scene_label(kScenes[state.range(0)]));
  const json j = shipped_scene(kScenes[state.range(0)]);
  lbdem::Simulation one(lbdem::load_scene_json(j)), two(lbdem::load_scene_json(j));
  const int max_threads = omp_get_max_threads();
  using clock = std::chrono::steady_clock;
  auto timed_step = [](lbdem::Simulation& sim, int threads) {
    omp_set_num_threads(threads);
    const auto t0 = clock::now();
    sim.step();
    return std::chrono::duration<double>(clock::now() - t0).count();
  };
  for (int k = 0; k < 3; ++k) timed_step(one, 1), timed_step(two, 2);  // warm-up (first maps)
  std::vector<double> t1, t2;
  for (auto _ : state) {
    t1.push_back(timed_step(one, 1));
    t2.push_back(timed_step(two, 2));
  }
  omp_set_num_threads(max_threads);
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double m1 = median(t1), m2 = median(t2);
  state.counters["ms_1thread"] = 1e3 * m1;
  state.counters["ms_2threads"] = 1e3 * m2;
  state.counters["two_over_one"] = m2 > 0 ? m1 / m2 : 0.0;
}

}  // namespace

BENCHMARK(BM_CoupledStep)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CoupledStepScheme)
    ->ArgsProduct({{16, 32, 64}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_CoupledScene)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SceneThreads)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
