// Requirement (issue 4, point 6): a servo wall, v = G (σ_target − σ_measured) along its inward
// normal with G = α A/(Σkn δt), holds its target stress on a packing within ± 2 % after
// settling. Setting: 10 × 10 hexagonal packing of the paper's discs (d = 2 mm, kn = 2.5e4,
// ks = 1e4 N/m, μ = 0.2), loose (centre distance 1.02 d), between fixed left and bottom walls
// and servo right and top walls with the paper's confining stress 111 Pa (§4.1), no gravity.
// Stress = wall force / (length × t), the length being the span between the perpendicular walls.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "lbdem/dem/dem_system.hpp"
#include "reference.hpp"
#include "results.hpp"

namespace {
using lbdem::verify::Reference;
using lbdem::verify::Results;

TEST(Servo, HoldsTargetStressAfterSettling) {
  const Reference ref("dem_servo");
  auto& res = Results::of("dem_servo");
  const double r = 1e-3, target = ref.value("confining_stress");
  lbdem::SolidsScene s;
  lbdem::Material grain;
  grain.density = 2650;
  grain.kn = 2.5e4;
  grain.ks = 1e4;
  grain.friction = 0.2;
  grain.damping_ratio = 0.5;
  s.materials["grain"] = grain;
  const double m = 2650 * std::numbers::pi * r * r;
  const double tc = std::numbers::pi * std::sqrt(0.5 * m / grain.kn);
  s.dt = tc / 50;
  const int cols = 10, rows = 10;
  const double a = 1.02 * 2 * r;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      s.particles.push_back({"grain", {r + (i + 0.5 * (j % 2)) * a, r + j * 0.5 * std::sqrt(3.0) * a}, r, {0, 0}, 0, false});
  const double width = (cols + 0.5) * a + 0.2 * r, height = (rows - 1) * 0.5 * std::sqrt(3.0) * a + 2.2 * r;
  lbdem::WallMotion servo;
  servo.type = lbdem::WallMotion::Type::Servo;
  servo.target_stress = target;
  servo.gain = ref.value("servo_gain");
  servo.max_velocity = 0.05;
  auto wall = [&](const char* name, lbdem::Vec2 point, lbdem::Vec2 normal, bool is_servo) {
    lbdem::Wall w;
    w.name = name;
    w.point = point;
    w.normal = normal;
    if (is_servo) w.motion = servo;
    s.walls.push_back(w);
  };
  wall("left", {0, 0}, {1, 0}, false);
  wall("right", {width, 0}, {-1, 0}, true);
  wall("bottom", {0, 0}, {0, 1}, false);
  wall("top", {0, height}, {0, -1}, true);
  auto dem = lbdem::dem::make_dem(s, lbdem::Domain{{width, height}, 1.0});
  const double duration = ref.value("duration"), settle = ref.value("settling_time");
  std::vector<double> t, right, top, left, bottom;
  double worst_right = 0, worst_top = 0;
  while (dem.time() < duration) {
    dem.step();
    if (dem.step_count() % 10 == 0) {
      t.push_back(dem.time());
      right.push_back(dem.wall(1).stress);
      top.push_back(dem.wall(3).stress);
      left.push_back(dem.wall(0).stress);
      bottom.push_back(dem.wall(2).stress);
    }
    if (dem.time() >= settle) {
      worst_right = std::max(worst_right, std::abs(dem.wall(1).stress - target) / target);
      worst_top = std::max(worst_top, std::abs(dem.wall(3).stress - target) / target);
    }
  }
  res.series("servo_stress", {"t", "sigma_right", "sigma_top", "sigma_left", "sigma_bottom"}, {t, right, top, left, bottom});
  EXPECT_TRUE(res.check(ref, "max |σ − σ_target|/σ_target after settling, right servo wall", worst_right, "hold"));
  EXPECT_TRUE(res.check(ref, "max |σ − σ_target|/σ_target after settling, top servo wall", worst_top, "hold"));
  res.inform("stress on the fixed left wall at the end", dem.wall(0).stress, "Pa");
  res.inform("stress on the fixed bottom wall at the end", dem.wall(2).stress, "Pa");
  res.inform("right wall displacement", dem.wall(1).displacement, "m");
  res.inform("contacts per disc at the end", 2.0 * dem.monitors().contacts / dem.size());
}

}  // namespace
