// Requirements (issue 12, "What fails" 3; SPEC.md §6): the fluid is checked every step by the
// kernels' own reduction (lattice/step_health.hpp), and that check is as good as the full pass:
// - the fast kernel reduces to the same max 3/2 |u|² and min ρ as the reference kernel, bit for
//   bit (both collide each node with the same arithmetic; max and min are exact), for 1 and 2
//   threads, double and float, BGK and TRT, Zou–He sides and a moving obstacle;
// - the reduced speed is the speed of the stored state (check_health recomputes it from there);
// - a run checked by the reduction every step stops at the same step, with the same node and
//   quantity, as one checked by the full pass every step: for a NaN population, a negative
//   density, and an unstable cavity with and without a Mach bound.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "lbdem/core/error.hpp"
#include "lbdem/lattice/engine.hpp"
#include "lbdem/lattice/fluid.hpp"
#include "results.hpp"

namespace {

using lbdem::lbm::BoundaryType;
using lbdem::lbm::CollisionOperator;
using lbdem::lbm::Fluid;
using lbdem::lbm::FluidParams;
using lbdem::lbm::Precision;
using lbdem::lbm::StepHealth;
using lbdem::verify::Results;

FluidParams cavity(CollisionOperator op, int variant, int nx, int ny) {
  FluidParams p;
  p.nx = nx;
  p.ny = ny;
  p.tau = 0.7;
  p.collision = op;
  p.trt_magic = 0.25;
  p.precision = variant == 0 ? Precision::Double : Precision::Float;
  p.float_rounding =
      variant == 2 ? FluidParams::FloatRounding::Nearest : FluidParams::FloatRounding::Stochastic;
  for (int s = 0; s < 4; ++s) p.boundaries[s].type = BoundaryType::BounceBack;
  p.boundaries[lbdem::kYMax].velocity = {0.08, 0.0};
  p.body_force = {2e-5, -1e-5};
  return p;
}

FluidParams inlet(CollisionOperator op, int variant) {
  FluidParams p = cavity(op, variant, 203, 77);
  p.boundaries[lbdem::kXMin].type = p.boundaries[lbdem::kXMax].type = BoundaryType::Periodic;
  p.boundaries[lbdem::kYMin] = {BoundaryType::Velocity, {0.01, 0.03}, 1.0};
  p.boundaries[lbdem::kYMax] = {BoundaryType::Pressure, {0, 0}, 1.0};
  return p;
}

void add_obstacle(Fluid& f) {
  const double cx = 0.4 * f.nx(), cy = 0.5 * f.ny(), r = 0.15 * std::min(f.nx(), f.ny());
  for (int y = 1; y < f.ny() - 1; ++y)
    for (int x = 1; x < f.nx() - 1; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r) f.set_solid(x, y, true, {0.03, 0.0});
}

bool same(const StepHealth& a, const StepHealth& b) {
  return std::memcmp(&a.max_uu15, &b.max_uu15, sizeof(double)) == 0 &&
         std::memcmp(&a.min_rho, &b.min_rho, sizeof(double)) == 0 && a.finite == b.finite;
}

TEST(StepHealth, FastAndReferenceKernelsReduceTheSameBits) {
  Results& res = Results::of("lbm_kernels");
  int differing = 0;
  double worst_speed = 0.0;
  for (int scenario : {0, 1})
    for (CollisionOperator op : {CollisionOperator::BGK, CollisionOperator::TRT})
      for (int variant : {0, 1, 2}) {  // double, float (stochastic rounding), float (nearest)
        const FluidParams p = scenario == 0 ? cavity(op, variant, 203, 77) : inlet(op, variant);
        Fluid fast(p), plain(p);
        add_obstacle(fast);
        add_obstacle(plain);
        for (int s = 0; s < 30; ++s) {
          fast.step();
          plain.step_reference();
          if (!same(fast.step_health(), plain.step_health())) ++differing;
        }
        // The reduced speed is that of the stored state, up to the rounding into storage.
        const double reduced = std::sqrt(fast.step_health().max_uu15 / 1.5);
        worst_speed = std::max(worst_speed, std::abs(reduced - fast.max_speed()) / fast.max_speed());
        EXPECT_FALSE(fast.step_health().may_fail(0.5));
      }
  res.expect("steps whose health reduction differs in any bit, fast against reference kernel",
             double(differing), "health_bits");
  res.expect("max relative |reduced max speed − max speed of the stored state|, after 30 steps", worst_speed,
             "reduced_speed");
}

TEST(StepHealth, ThreadCountDoesNotChangeTheReduction) {
  Results& res = Results::of("lbm_kernels");
  int differing = 0;
  for (int variant : {0, 1}) {
    // Large enough to run the kernel in parallel (lattice/engine.hpp's thresholds, asserted).
    const FluidParams p = cavity(CollisionOperator::TRT, variant, 768, 384);
    Fluid one(p), two(p);
    add_obstacle(one);
    add_obstacle(two);
    EXPECT_GE(one.fluid_node_count(), std::max(lbdem::lbm::kParallelNodes, lbdem::lbm::kParallelNodesFloatArithmetic));
    for (int s = 0; s < 10; ++s) {
      omp_set_num_threads(1);
      one.step();
      omp_set_num_threads(2);
      two.step();
      if (!same(one.step_health(), two.step_health())) ++differing;
    }
  }
  res.expect("steps whose health reduction differs between 1 and 2 threads", double(differing),
             "health_bits");
}

/// Steps a fluid until `check` throws (or `max_steps`); returns the step, place and quantity.
template <class Check>
std::string run_until_caught(Fluid& f, int max_steps, const Check& check) {
  for (int s = 1; s <= max_steps; ++s) {
    f.step();
    try {
      check(f, s);
    } catch (const lbdem::NumericalError& e) {
      return std::to_string(e.step()) + " " + e.place() + " " + e.quantity();
    }
  }
  return "never";
}

TEST(StepHealth, PerStepReductionStopsWhereTheFullPassStops) {
  Results& res = Results::of("lbm_kernels");
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::string name;
    double mach_limit;
    void (*prepare)(Fluid&);
    double tau, lid;
  };
  const Case cases[] = {
      {"a NaN population", inf, [](Fluid& f) { f.set_population(7, 5, 2, std::nan("")); }, 0.7, 0.08},
      {"a negative density", inf,
       [](Fluid& f) {
         for (int y = 3; y < 7; ++y)
           for (int x = 3; x < 7; ++x) f.set_equilibrium(x, y, -0.5, {0.0, 0.0});
       },
       0.7, 0.08},
      {"an unstable cavity (τ = 0.5005, lid 0.5)", inf, [](Fluid&) {}, 0.5005, 0.5},
      {"an unstable cavity (τ = 0.5005, lid 0.5), Mach bound 1.5", 1.5, [](Fluid&) {}, 0.5005, 0.5},
  };
  for (const Case& c : cases) {
    FluidParams p = cavity(CollisionOperator::BGK, 0, 32, 32);
    p.tau = c.tau;
    p.body_force = {0.0, 0.0};
    p.boundaries[lbdem::kYMax].velocity = {c.lid, 0.0};
    Fluid reduced(p), full(p);
    c.prepare(reduced);
    c.prepare(full);
    const std::string a = run_until_caught(
        reduced, 20000, [&](const Fluid& f, int s) { f.check_step_health(s, c.mach_limit); });
    const std::string b =
        run_until_caught(full, 20000, [&](const Fluid& f, int s) { f.check_health(s, c.mach_limit); });
    EXPECT_NE(b, "never") << c.name;
    EXPECT_EQ(a, b) << c.name;
    res.inform(c.name + ": caught by the per-step reduction at the step of the full pass (1 = yes)",
               a == b && b != "never" ? 1.0 : 0.0, "", a);
  }
}

// A monitor row reads the fluid once (Fluid::moments, sim/simulation.cpp): its mass, momentum
// and largest speed must be the bits of the three separate passes it replaces, for 1 and 2
// threads and every storage, and its finiteness flag must catch what check_health catches.
TEST(FluidMoments, OnePassIsBitwiseTheSeparateSums) {
  auto bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (int variant : {0, 1, 2})
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      Fluid f(cavity(CollisionOperator::TRT, variant, 203, 77));
      add_obstacle(f);
      for (int s = 0; s < 40; ++s) f.step();
      const auto m = f.moments();
      const auto j = f.total_momentum();
      EXPECT_TRUE(bits(m.mass, f.total_mass())) << variant << " " << threads;
      EXPECT_TRUE(bits(m.momentum[0], j[0]) && bits(m.momentum[1], j[1])) << variant << " " << threads;
      EXPECT_TRUE(bits(m.max_speed, f.max_speed())) << variant << " " << threads;
      EXPECT_GT(m.max_speed, 0.0);
      EXPECT_TRUE(m.finite);
    }
  omp_set_num_threads(2);
  Fluid nan(cavity(CollisionOperator::BGK, 0, 32, 32)), negative(cavity(CollisionOperator::BGK, 0, 32, 32));
  nan.set_population(7, 5, 2, std::nan(""));
  negative.set_equilibrium(4, 4, -0.5, {0.0, 0.0});
  EXPECT_FALSE(nan.moments().finite);
  EXPECT_FALSE(negative.moments().finite);
  EXPECT_THROW(nan.check_health(0), lbdem::NumericalError);
  EXPECT_THROW(negative.check_health(0), lbdem::NumericalError);
}

}  // namespace
