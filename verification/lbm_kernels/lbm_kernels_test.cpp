// Requirements (issue 3 item 5, §1.1 monitors, SPEC.md §6):
// - the fast kernel (fused runs, OpenMP, cached or non-temporal stores) equals the plain
//   reference kernel bit for bit, in double and float, BGK and TRT, with walls, a moving lid,
//   a solid obstacle, a body force and Zou–He velocity/pressure sides; with the coupling's batch
//   link exchange too (populations, f̃_α and f_ᾱ per link);
// - 1 and 2 threads give bitwise identical states;
// - solid nodes are not collided (their stored populations do not change);
// - check_health names the step, the node and the quantity (NumericalError → exit 3);
// - the batch link exchange gives the momentum exchange (eq. 17): at steady state the force on all
//   walls and obstacles balances the body force.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/lattice/engine.hpp"
#include "lbdem/lattice/fluid.hpp"
#include "lbdem/scene/derived.hpp"
#include "reference.hpp"
#include "results.hpp"

namespace {

using lbdem::lbm::CollisionOperator;
using lbdem::lbm::Precision;
using lbdem::lbm::BoundaryType;
using lbdem::lbm::Fluid;
using lbdem::lbm::FluidParams;
using lbdem::verify::Reference;
using lbdem::verify::Results;

const Reference& ref() { return Reference::of("lbm_kernels"); }

enum class Scenario { Cavity, PressureChannel, VelocityInlet };

FluidParams make(Scenario scenario, CollisionOperator op, Precision precision, FluidParams::Stores stores, int nx, int ny) {
  FluidParams p;
  p.nx = nx;
  p.ny = ny;
  p.tau = 0.7;
  p.collision = op;
  p.precision = precision;
  p.stores = stores;
  p.trt_magic = 0.25;
  switch (scenario) {
    case Scenario::Cavity:  // walls all round, moving lid, body force
      for (int s = 0; s < 4; ++s) p.boundaries[s].type = BoundaryType::BounceBack;
      p.boundaries[lbdem::kYMax].velocity = {0.08, 0.0};
      p.body_force = {2e-5, -1e-5};
      break;
    case Scenario::PressureChannel:
      p.boundaries[lbdem::kXMin] = {BoundaryType::Pressure, {0, 0}, 1.004};
      p.boundaries[lbdem::kXMax] = {BoundaryType::Pressure, {0, 0}, 0.998};
      p.boundaries[lbdem::kYMin].type = BoundaryType::BounceBack;
      p.boundaries[lbdem::kYMax].type = BoundaryType::BounceBack;
      break;
    case Scenario::VelocityInlet:  // velocity in at y_min, pressure out at y_max, x periodic
      p.boundaries[lbdem::kYMin] = {BoundaryType::Velocity, {0.01, 0.03}, 1.0};
      p.boundaries[lbdem::kYMax] = {BoundaryType::Pressure, {0, 0}, 1.0};
      p.body_force = {1e-5, 0.0};
      break;
  }
  return p;
}

void add_obstacle(Fluid& f) {
  const double cx = 0.4 * f.nx(), cy = 0.5 * f.ny(), r = 0.15 * std::min(f.nx(), f.ny());
  for (int y = 0; y < f.ny(); ++y)
    for (int x = 1; x < f.nx() - 1; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r && y > 0 && y < f.ny() - 1)
        f.set_solid(x, y, true, {0.03, 0.0});  // a moving body: eq. (16) on its links (resting along y)
}

/// Max |difference| over all populations of all fluid nodes, and the count of differing values.
std::pair<double, long> compare(const Fluid& a, const Fluid& b) {
  double worst = 0.0;
  long differing = 0;
  for (int y = 0; y < a.ny(); ++y)
    for (int x = 0; x < a.nx(); ++x) {
      if (a.is_solid(x, y)) continue;
      for (int i = 0; i < 9; ++i) {
        const double pa = a.population(x, y, i), pb = b.population(x, y, i);
        if (std::memcmp(&pa, &pb, sizeof(double)) != 0) ++differing;
        worst = std::max(worst, std::abs(pa - pb));
      }
    }
  return {worst, differing};
}

TEST(LbmKernels, FastEqualsReference) {
  Results& res = Results::of("lbm_kernels");
  const int steps = static_cast<int>(ref().value("steps"));
  long total_differing = 0;
  for (Scenario scenario : {Scenario::Cavity, Scenario::PressureChannel, Scenario::VelocityInlet})
    for (CollisionOperator op : {CollisionOperator::BGK, CollisionOperator::TRT, CollisionOperator::MRT})
      for (int variant : {0, 1, 2})  // double, float (stochastic rounding), float (nearest)
        for (auto stores : {FluidParams::Stores::Cached, FluidParams::Stores::Streaming}) {
          const Precision precision = variant == 0 ? Precision::Double : Precision::Float;
          FluidParams p = make(scenario, op, precision, stores, 203, 77);
          p.float_rounding = variant == 2 ? FluidParams::FloatRounding::Nearest : FluidParams::FloatRounding::Stochastic;
          Fluid fast(p), plain(p);
          add_obstacle(fast);
          add_obstacle(plain);
          for (int s = 0; s < steps; ++s) {
            // The body stops, then moves again: links switch between the resting (copy) and the
            // moving (eq. 16) path of the fast kernel; the split must follow the velocities.
            if (s == steps / 3 || s == 2 * steps / 3) {
              const lbdem::lbm::Vec u = s == steps / 3 ? lbdem::lbm::Vec{0.0, 0.0} : lbdem::lbm::Vec{-0.02, 0.01};
              for (Fluid* f : {&fast, &plain})
                for (int y = 0; y < f->ny(); ++y)
                  for (int x = 0; x < f->nx(); ++x)
                    if (f->is_solid(x, y)) f->set_solid_velocity(x, y, u);
            }
            fast.step();
            plain.step_reference();
          }
          fast.check_health(steps);
          const auto [worst, differing] = compare(fast, plain);
          total_differing += differing;
          const std::string tag = std::string(scenario == Scenario::Cavity ? "cavity" : scenario == Scenario::PressureChannel
                                                                                   ? "Zou-He pressure channel"
                                                                                   : "Zou-He velocity inlet") +
                                  ", " + lbdem::lbm::collision_name(op) + ", " +
                                  (variant == 0 ? "double" : variant == 1 ? "float (stochastic rounding)" : "float (nearest)") + ", " +
                                  (stores == FluidParams::Stores::Cached ? "cached stores" : "non-temporal stores");
          res.expect("max |fast − reference| after " + std::to_string(steps) + " steps, " + tag, worst,
                     "fast_vs_reference");
          res.inform("populations differing in any bit, " + tag, double(differing));
        }
  res.inform("bitwise identical (all cases): 1 = yes", total_differing == 0 ? 1.0 : 0.0);
}

TEST(LbmKernels, LinkExchangeFastEqualsReference) {
  // The coupling's batch link exchange: the fast path does the links in the kernel's row pass
  // (boundary/bounce_back.hpp), the reference in a pass of its own; populations, f̃_α and f_ᾱ
  // must agree bit for bit, with a u_w that differs from link to link (a spinning body).
  Results& res = Results::of("lbm_kernels");
  const int steps = static_cast<int>(ref().value("steps"));
  double worst = 0.0;
  long total_differing = 0;
  for (Scenario scenario : {Scenario::Cavity, Scenario::PressureChannel, Scenario::VelocityInlet})
    for (int variant : {0, 1, 2})
      for (auto stores : {FluidParams::Stores::Cached, FluidParams::Stores::Streaming}) {
        FluidParams p = make(scenario, CollisionOperator::TRT, variant == 0 ? Precision::Double : Precision::Float,
                             stores, 203, 77);
        p.float_rounding = variant == 2 ? FluidParams::FloatRounding::Nearest : FluidParams::FloatRounding::Stochastic;
        Fluid fast(p), plain(p);
        add_obstacle(fast);
        add_obstacle(plain);
        Fluid::LinkExchange fx, px;
        fast.set_link_exchange(&fx);
        plain.set_link_exchange(&px);
        for (int s = 0; s < steps; ++s) {
          for (auto [f, x] : {std::pair{&fast, &fx}, std::pair{&plain, &px}}) {
            const auto& links = f->boundary_links();
            x->velocity.resize(links.size());
            for (std::size_t k = 0; k < links.size(); ++k)  // resting every third link
              x->velocity[k] = k % 3 == 0 ? f->link_velocity(links[k])
                                          : lbdem::lbm::Vec{0.02 * std::sin(0.1 * double(k + s)), -0.01};
          }
          fast.step();
          plain.step_reference();
          for (std::size_t k = 0; k < fx.f_out.size(); ++k)
            for (auto [a, b] : {std::pair{fx.f_out[k], px.f_out[k]}, std::pair{fx.f_back[k], px.f_back[k]}}) {
              if (std::memcmp(&a, &b, sizeof(double)) != 0) ++total_differing;
              worst = std::max(worst, std::abs(a - b));
            }
        }
        const auto [w, differing] = compare(fast, plain);
        worst = std::max(worst, w);
        total_differing += differing;
        fast.set_link_exchange(nullptr);
        plain.set_link_exchange(nullptr);
      }
  res.expect("max |fast − reference| with the link exchange (populations, f_out, f_back), TRT, all scenarios", worst,
             "fast_vs_reference");
  res.inform("values differing in any bit with the link exchange (all cases)", double(total_differing));
}

// MRT (collision/collision.hpp) with s_e = s_ε = ω⁺ relaxes every even moment at ω⁺ and every
// odd one at ω⁻: it is TRT. With Λ = (τ − ½)² as well (τ⁻ = τ) every rate is 1/τ: it is BGK.
// Same cavity, obstacle and body force as above; only the arithmetic's order differs.
TEST(LbmKernels, MrtWithTrtOrBgkRatesIsThatOperator) {
  Results& res = Results::of("lbm_kernels");
  const int steps = static_cast<int>(ref().value("steps"));
  for (CollisionOperator as : {CollisionOperator::TRT, CollisionOperator::BGK}) {
    FluidParams p = make(Scenario::Cavity, as, Precision::Double, FluidParams::Stores::Cached, 203, 77);
    if (as == CollisionOperator::BGK) p.trt_magic = (p.tau - 0.5) * (p.tau - 0.5);
    FluidParams q = p;
    q.collision = CollisionOperator::MRT;
    q.mrt_bulk_rate = q.mrt_epsilon_rate = 1.0 / p.tau;
    Fluid other(p), mrt(q);
    add_obstacle(other);
    add_obstacle(mrt);
    for (int s = 0; s < steps; ++s) {
      other.step();
      mrt.step();
    }
    const auto [worst, differing] = compare(mrt, other);
    res.expect(std::string("max |MRT − ") + lbdem::lbm::collision_name(as) + "| with its rates after " +
                   std::to_string(steps) + " steps, cavity",
               worst, "mrt_as_trt_or_bgk");
    res.inform(std::string("populations differing from ") + lbdem::lbm::collision_name(as), double(differing));
  }
  // And the rates matter: at L&L's s_e = 1.64, s_ε = 1.54 the state differs from TRT's.
  FluidParams p = make(Scenario::Cavity, CollisionOperator::TRT, Precision::Double, FluidParams::Stores::Cached, 203, 77);
  FluidParams q = p;
  q.collision = CollisionOperator::MRT;
  Fluid trt(p), mrt(q);
  for (int s = 0; s < steps; ++s) {
    trt.step();
    mrt.step();
  }
  res.expect("max |MRT(1.64, 1.54) − TRT| after " + std::to_string(steps) + " steps (the rates act)",
             compare(mrt, trt).first, "mrt_rates_act");
}

TEST(LbmKernels, ThreadCountDoesNotChangeTheResult) {
  Results& res = Results::of("lbm_kernels");
  // Large enough to run the kernel in parallel (lattice/engine.hpp's thresholds, asserted).
  for (Precision precision : {Precision::Double, Precision::Float}) {
  const FluidParams p = make(Scenario::Cavity, CollisionOperator::TRT, precision, FluidParams::Stores::Auto, 768, 384);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Fluid f(p);
    add_obstacle(f);
    EXPECT_GE(f.fluid_node_count(), std::max(lbdem::lbm::kParallelNodes, lbdem::lbm::kParallelNodesFloatArithmetic));
    for (int s = 0; s < 50; ++s) f.step();
    return f;
  };
  const Fluid one = run(1);
  const Fluid two = run(2);
  omp_set_num_threads(2);
  const auto [worst, differing] = compare(one, two);
  res.expect(std::string("populations differing between 1 and 2 threads, ") +
                 (precision == Precision::Double ? "double" : "float"),
             double(differing), "threads");
  (void)worst;
  }
}

TEST(LbmKernels, SolidNodesAreNotCollided) {
  Results& res = Results::of("lbm_kernels");
  FluidParams p = make(Scenario::Cavity, CollisionOperator::BGK, Precision::Double, FluidParams::Stores::Auto, 64, 64);
  Fluid f(p);
  add_obstacle(f);
  // The centre of the obstacle has no fluid neighbour: no link writes into it, so if it is
  // skipped by the kernel, its populations stay as they are, in both lattices.
  const int cx = static_cast<int>(0.4 * 64), cy = 32;
  ASSERT_TRUE(f.is_solid(cx, cy));
  f.set_population(cx, cy, 3, 0.123);
  f.step();
  f.step();
  res.expect_against("interior solid population after 2 steps", f.population(cx, cy, 3), 0.123,
                     "solid_untouched");
  EXPECT_TRUE(std::isnan(f.density(cx, cy)));
}

TEST(LbmKernels, HealthCheckNamesStepPlaceAndQuantity) {
  FluidParams p = make(Scenario::Cavity, CollisionOperator::BGK, Precision::Double, FluidParams::Stores::Auto, 32, 24);
  {
    Fluid f(p);
    f.step();
    EXPECT_NO_THROW(f.check_health(1));
    f.set_population(7, 5, 2, std::nan(""));
    try {
      f.check_health(42);
      ADD_FAILURE() << "no NumericalError for a NaN population";
    } catch (const lbdem::NumericalError& e) {
      EXPECT_EQ(e.step(), 42);
      EXPECT_EQ(e.place(), "node (7, 5)");
      EXPECT_EQ(e.quantity(), "density = nan");
    }
  }
  {
    Fluid f(p);
    f.set_equilibrium(3, 4, -0.5, {0.0, 0.0});
    try {
      f.check_health(7);
      ADD_FAILURE() << "no NumericalError for a negative density";
    } catch (const lbdem::NumericalError& e) {
      EXPECT_EQ(e.place(), "node (3, 4)");
      EXPECT_EQ(e.quantity().rfind("density = -0.5", 0), 0u) << e.quantity();
    }
  }
  {
    Fluid f(p);
    f.set_equilibrium(10, 11, 1.0, {0.3, 0.0});  // Ma = 0.52
    EXPECT_NO_THROW(f.check_health(1));
    try {
      f.check_health(9, 0.5);
      ADD_FAILURE() << "no NumericalError above the Mach bound";
    } catch (const lbdem::NumericalError& e) {
      EXPECT_EQ(e.place(), "node (10, 11)");
      EXPECT_NE(e.quantity().find("Mach"), std::string::npos) << e.quantity();
    }
  }
  // A blow-up is caught by the health check within the steps it takes to become non-finite.
  {
    FluidParams q = make(Scenario::Cavity, CollisionOperator::BGK, Precision::Double, FluidParams::Stores::Auto, 32, 32);
    q.tau = 0.5005;
    q.boundaries[lbdem::kYMax].velocity = {0.5, 0.0};
    Fluid f(q);
    bool caught = false;
    for (int s = 1; s <= 20000 && !caught; ++s) {
      f.step();
      try {
        f.check_health(s);
      } catch (const lbdem::NumericalError& e) {
        caught = true;
        Results::of("lbm_kernels").inform("unstable cavity (τ = 0.5005, lid 0.5) stopped at step", double(e.step()), "",
                                          e.what());
      }
    }
    EXPECT_TRUE(caught);
  }
}

TEST(LbmKernels, LinkExchangeGivesMomentumExchangeBalancingTheBodyForce) {
  Results& res = Results::of("lbm_kernels");
  FluidParams p;
  p.nx = 48;
  p.ny = 24;
  p.tau = 0.9;
  p.collision = CollisionOperator::TRT;
  p.body_force = {2e-6, 0.0};
  p.boundaries[lbdem::kYMin].type = BoundaryType::BounceBack;
  p.boundaries[lbdem::kYMax].type = BoundaryType::BounceBack;
  Fluid f(p);
  for (int y = 8; y < 16; ++y)
    for (int x = 20; x < 26; ++x) f.set_solid(x, y, true);
  for (int s = 0; s < 40000; ++s) f.step();
  double force_x = 0.0, force_y = 0.0;
  // Eq. (17): each link transfers e_α (f̃_α + f_ᾱ) per step to the solid: the obstacle's links
  // through the link exchange, the walls' read before the step (Fluid::wall_link_populations).
  const auto& links = f.boundary_links();
  Fluid::LinkExchange exchange, walls;
  for (const auto& l : links) exchange.velocity.push_back(f.link_velocity(l));
  f.wall_link_populations(walls);
  const auto wall_links = f.wall_links();
  f.set_link_exchange(&exchange);
  f.step();
  auto add = [&](const std::vector<lbdem::lbm::BoundaryLink>& list, const Fluid::LinkExchange& x) {
    for (std::size_t k = 0; k < list.size(); ++k) {
      force_x += lbdem::lbm::d2q9::ex[list[k].direction] * (x.f_out[k] + x.f_back[k]);
      force_y += lbdem::lbm::d2q9::ey[list[k].direction] * (x.f_out[k] + x.f_back[k]);
    }
  };
  add(links, exchange);
  add(wall_links, walls);
  EXPECT_GT(wall_links.size(), 0u);
  f.set_link_exchange(nullptr);
  const double body_force_total = p.body_force[0] * double(f.fluid_node_count());
  res.expect_against("momentum exchange on walls + obstacle / total body force", force_x / body_force_total,
                     1.0, "force_balance");
  res.expect_against("transverse momentum exchange / total body force", force_y / body_force_total, 0.0,
                     "force_balance");
}

}  // namespace

namespace {

/// The SI scene → lattice conversion that derive() does (scene/derived.hpp):
/// δx = 1e-4 m, δt = 1e-3 s, ρ0 = 1000 kg/m³, ν = 1e-6 m²/s give τ = ½ + 3νδt/δx² = 0.8 (eq. 2);
/// −∇p/ρ0 = 2e-3 m/s² is 2e-5 δx/δt²; 0.5 Pa gauge is 0.05 in units of ρ0δx²/δt² = 10 Pa,
/// hence ρ = 1 + 3·0.05 (eq. 8); 0.01 m/s is 0.1 δx/δt.
TEST(LbmKernels, SceneConversionToLatticeUnits) {
  Results& res = Results::of("lbm_kernels");
  lbdem::FluidScene scene;
  scene.density = 1000.0;
  scene.viscosity = 1e-6;
  scene.pressure_gradient = {-2.0, 0.0};
  scene.body_acceleration = {0.0, -1e-3};
  scene.boundaries[lbdem::kXMin].type = BoundaryType::Pressure;
  scene.boundaries[lbdem::kXMin].pressure = 0.5;
  scene.boundaries[lbdem::kXMax].type = BoundaryType::Pressure;
  scene.boundaries[lbdem::kYMax].type = BoundaryType::BounceBack;
  scene.boundaries[lbdem::kYMax].velocity = {0.01, 0.0};
  scene.boundaries[lbdem::kYMin].type = BoundaryType::BounceBack;
  const lbdem::Units units(1e-4, 1e-3, 1000.0);
  const double tau = lbdem::Units::tau_from(scene.viscosity, units.dx(), units.dt());  // eq. (2)
  const FluidParams p = lbdem::fluid_params(scene, units, tau, 40, 20);
  const struct {
    const char* what;
    double got, expected;
  } rows[] = {{"tau", p.tau, 0.8},
              {"body force x (pressure gradient)", p.body_force[0], 2e-5},
              {"body force y (gravity)", p.body_force[1], -1e-5},
              {"inlet density", p.boundaries[lbdem::kXMin].density, 1.15},
              {"outlet density (0 Pa gauge)", p.boundaries[lbdem::kXMax].density, 1.0},
              {"lid velocity", p.boundaries[lbdem::kYMax].velocity[0], 0.1}};
  for (const auto& r : rows)
    res.expect_against(std::string("scene conversion: ") + r.what, r.got, r.expected, "scene_conversion");
  EXPECT_EQ(p.nx, 40);
  EXPECT_EQ(p.ny, 20);
  EXPECT_NO_THROW(Fluid{p});
}

}  // namespace
