// Contact overlaps in `lbdem check`: the initial ones, and the largest one expected from the
// impact, weight and servo terms (scene/overlaps.hpp; eq. (9)'s linear spring).
#include "lbdem/scene/overlaps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/dem/dem_system.hpp"
#include "lbdem/dem/species_mixing.hpp"

namespace lbdem {

OverlapEstimate estimate_overlap(const SolidsScene& s, const Domain& domain, double settling_velocity) {
  OverlapEstimate e;
  if (s.particles.empty()) return e;
  const double g = std::hypot(s.gravity[0], s.gravity[1]);
  // "Up": against gravity; heights are positions projected on it.
  const Vec2 up = g > 0 ? Vec2{-s.gravity[0] / g, -s.gravity[1] / g} : Vec2{0.0, 1.0};
  auto height = [&](const Vec2& x) { return x[0] * up[0] + x[1] * up[1]; };

  // The fastest disc and the fastest wall (any stage) set the approach speed a disc can meet.
  double fastest_disc = 0.0, fastest_wall = 0.0, rmin = INFINITY, servo = 0.0;
  double top = -INFINITY, bottom = INFINITY;
  for (const auto& p : s.particles) {
    fastest_disc = std::max(
        fastest_disc, std::hypot(p.velocity[0], p.velocity[1]) + std::abs(p.angular_velocity) * p.radius);
    rmin = std::min(rmin, p.radius);
    top = std::max(top, height(p.position) - p.radius);
    bottom = std::min(bottom, height(p.position) - p.radius);
  }
  auto visit = [&](const WallMotion& m) {
    if (m.type == WallMotion::Type::Velocity) fastest_wall = std::max(fastest_wall, std::abs(m.velocity));
    if (m.type == WallMotion::Type::Servo) {
      servo = std::max(servo, m.target_stress);
      if (m.max_velocity > 0) fastest_wall = std::max(fastest_wall, m.max_velocity);
    }
  };
  for (const auto& w : s.walls) visit(w.motion);
  // A floor is a wall facing up (its normal within 60° of "up"); the highest one below the
  // lowest disc is the support, else the lowest disc itself (a disc resting on the others).
  double support = bottom;
  bool floor = false;
  for (const auto& w : s.walls) {
    const double n = std::hypot(w.normal[0], w.normal[1]);
    if (g > 0 && (w.normal[0] * up[0] + w.normal[1] * up[1]) / n > 0.5 && height(w.point) <= bottom + 1e-12) {
      support = floor ? std::max(support, height(w.point)) : height(w.point);
      floor = true;
    }
  }
  // The highest disc's drop until it touches the support (its lowest point falls to it).
  const double fall = std::max(0.0, top - support);
  double fall_speed = std::sqrt(2.0 * g * fall);
  if (settling_velocity > 0) fall_speed = std::min(fall_speed, settling_velocity);
  // Hexagonal layers of the smallest discs that fit above the lowest one (at most all discs).
  const double layers =
      std::min(double(s.particles.size()), 1.0 + std::floor(fall / (std::sqrt(3.0) * rmin)));

  for (const auto& p : s.particles) {
    const auto& mat = s.materials.at(p.material);
    const double mass = dem::disc_mass(mat.density, p.radius, domain.thickness);
    double k = mat.kn;
    for (const auto& w : s.walls) k = std::min(k, dem::series_mean(mat.kn, s.materials.at(w.material).kn));
    if (!(k > 0) || !std::isfinite(k)) continue;  // check_stability refuses these (critical step)
    const double own = std::hypot(p.velocity[0], p.velocity[1]) + std::abs(p.angular_velocity) * p.radius;
    const double v0 = own + std::max(fastest_disc, fastest_wall);
    const double v = std::sqrt(v0 * v0 + fall_speed * fall_speed);
    const double impact = v * std::sqrt(mass / k) / p.radius;
    const double weight = layers * mass * g / k / p.radius;
    const double stress = servo * 2.0 * p.radius * domain.thickness / k / p.radius;
    // A linear spring under the constant load F = k (δ_w + δ_s) hit at v: ½ m v² + F δ = ½ k δ²
    // gives δ = F/k + √((F/k)² + m v²/k), exact for one disc dropped on a floor.
    const double load = weight + stress;
    const double ratio = load + std::sqrt(load * load + impact * impact);
    if (ratio > e.ratio) {
      e = {ratio, v, impact, weight, stress, p.material};
    }
  }
  return e;
}

double overlap_bound(const SolidsScene& solids, const OverlapEstimate& estimate) {
  if (solids.max_overlap_ratio) return *solids.max_overlap_ratio;
  return std::min(kMaxOverlapRatioCap, std::max(kDefaultOverlapRatio, kOverlapMargin * estimate.ratio));
}

void check_overlaps(const SolidsScene& s, const OverlapEstimate& estimate) {
  const double allowed = s.max_overlap_ratio.value_or(kDefaultOverlapRatio);
  // Disc–disc overlaps beyond the allowed fraction of the smaller radius. The discs are sorted
  // into square cells of side 2 r_max and each is compared only with the discs of its own and
  // the eight neighbouring cells: O(n log n) for any arrangement of discs that do not overlap
  // (the former sweep along x was O(n²) for a column sharing one x, issue 12 what fails 2), and
  // the first overlapping pair ends the search.
  const std::size_t n = s.particles.size();
  double rmax = 0, xmin = INFINITY, ymin = INFINITY;
  for (const auto& p : s.particles) {
    rmax = std::max(rmax, p.radius);
    xmin = std::min(xmin, p.position[0]);
    ymin = std::min(ymin, p.position[1]);
  }
  using Cell = std::pair<std::int64_t, std::int64_t>;
  // The loader keeps the discs inside the domain; the clamp only keeps a huge domain over tiny
  // discs from overflowing the index (clamped cells hold more discs, the distances decide).
  auto index = [&](double v, double lo) {
    return std::int64_t(std::min(std::floor((v - lo) / (2.0 * rmax)), 1e15));
  };
  std::vector<Cell> cell(n);
  for (std::size_t i = 0; i < n; ++i)
    cell[i] = {index(s.particles[i].position[0], xmin), index(s.particles[i].position[1], ymin)};
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cell[a] < cell[b]; });
  auto in_cell = [&](const Cell& c) {
    return std::equal_range(order.begin(), order.end(), c, [&](const auto& l, const auto& r) {
      if constexpr (std::is_same_v<std::decay_t<decltype(l)>, Cell>)
        return l < cell[r];
      else
        return cell[l] < r;
    });
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = s.particles[i];
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto [first, last] = in_cell({cell[i].first + dx, cell[i].second + dy});
        for (auto it = first; it != last; ++it) {
          const std::size_t j = *it;
          if (j <= i) continue;  // each pair once
          const auto& q = s.particles[j];
          const double dist = std::hypot(q.position[0] - p.position[0], q.position[1] - p.position[1]);
          const double overlap = p.radius + q.radius - dist;
          if (overlap > allowed * std::min(p.radius, q.radius)) {
            std::ostringstream m;
            m.precision(4);
            m << "particles " << i << " and " << j << " overlap by " << overlap
              << " m, more than max_overlap_ratio = " << allowed << " of the smaller radius";
            throw SceneError(particle_path(s, i), m.str());
          }
        }
      }
  }
  // Disc–wall overlaps beyond the same fraction of the radius (a wall is a plane whose normal
  // points into the sample; a moved wall or a flipped normal was refused only by the run).
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const auto& wall = s.walls[w];
    const double norm = std::hypot(wall.normal[0], wall.normal[1]);
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      const auto& p = s.particles[i];
      const double overlap = p.radius - ((p.position[0] - wall.point[0]) * wall.normal[0] +
                                         (p.position[1] - wall.point[1]) * wall.normal[1]) /
                                            norm;
      if (overlap > allowed * p.radius) {
        std::ostringstream m;
        m.precision(4);
        m << "particle " << i << " overlaps wall " << w << " ('" << wall.name << "') by " << overlap
          << " m, more than max_overlap_ratio = " << allowed
          << " of its radius (the wall's normal points into the sample)";
        throw SceneError(particle_path(s, i), m.str());
      }
    }
  }
  if (!s.max_overlap_ratio && estimate.ratio >= kMaxOverlapRatioCap) {
    std::ostringstream m;
    m.precision(3);
    m << "the contacts are expected to overlap by " << estimate.ratio << " of the radius (impact at "
      << estimate.impact_velocity << " m/s: " << estimate.impact_ratio << ", weight " << estimate.weight_ratio
      << ", servo " << estimate.servo_ratio << "; scene/overlaps.hpp), at or above " << kMaxOverlapRatioCap
      << ", where discs pass through each other: stiffen kn or lower the drop";
    throw SceneError("/solids/materials/" + estimate.material + "/kn", m.str());
  }
}

}  // namespace lbdem
