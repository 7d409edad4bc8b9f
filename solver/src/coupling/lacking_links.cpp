// The rest pressure on the links a disc lacks (coupling/lacking_links.hpp; eqs. 17–19 about the
// rest state).
#include "lbdem/coupling/lacking_links.hpp"

#include <cmath>

#include "lbdem/lattice/d2q9.hpp"

namespace lbdem::coupling {

void LackingLinks::reset(const Bodies& bodies) {
  sums_.assign(std::size_t(bodies.size()), Sums{});
  const dem::PeriodicBox& box = bodies.box();
  for (std::size_t axis = 0; axis < 2; ++axis)
    period_[axis] = box.periodic[axis] ? std::int64_t(std::lround(box.length[axis])) : 0;
}

void LackingLinks::add(const Bodies& bodies, int b, const lbm::BoundaryLink& l) {
  const Bodies::Body& o = bodies[b];
  if (o.shape != Bodies::Shape::Disc) return;
  Sums& s = sums_[std::size_t(b)];
  if (!s.anchored) {
    s.ax = int(std::floor(o.cx));
    s.ay = int(std::floor(o.cy));
    s.anchored = true;
  }
  // x_f − A as the minimum image on a periodic axis (a disc is smaller than half a period,
  // bodies.hpp), in integers.
  auto image = [&](int axis, std::int64_t v) {
    const std::int64_t n = period_[std::size_t(axis)];
    if (n == 0) return v;
    return v > n / 2 ? v - n : (v < -n / 2 ? v + n : v);
  };
  const std::int64_t dx = image(0, l.x - s.ax), dy = image(1, l.y - s.ay);
  const int a = l.direction;
  ++s.n[std::size_t(a)];
  s.px[std::size_t(a)] += 2 * dx + lbm::d2q9::ex[a];
  s.py[std::size_t(a)] += 2 * dy + lbm::d2q9::ey[a];
}

Load LackingLinks::load(const Bodies& bodies, int b) const {
  const Bodies::Body& o = bodies[b];
  if (o.shape != Bodies::Shape::Disc || std::size_t(b) >= sums_.size()) return {};
  const Sums& s = sums_[std::size_t(b)];
  if (!s.anchored) return {};
  const double rx = o.cx - s.ax, ry = o.cy - s.ay;  // R − A
  Load out;
  // Directions α = 1..4 with their opposites ᾱ = α + 4 (e_ᾱ = −e_α); ρ0 = 1.
  for (int a = 1; a <= 4; ++a) {
    const int c = lbm::d2q9::opposite[a];
    const std::int64_t dn = s.n[std::size_t(a)] - s.n[std::size_t(c)];
    const std::int64_t dpx = s.px[std::size_t(a)] - s.px[std::size_t(c)];
    const std::int64_t dpy = s.py[std::size_t(a)] - s.py[std::size_t(c)];
    const double ex = lbm::d2q9::ex[a], ey = lbm::d2q9::ey[a], w = lbm::d2q9::w[a];
    if (dn != 0) {
      out.fx -= 2.0 * w * double(dn) * ex;
      out.fy -= 2.0 * w * double(dn) * ey;
    }
    // (x_w − R) × e_α summed with the doubled arm 2(x_w − A) − 2(R − A): the integer part
    // (dpx, dpy) × e_α first, exact.
    const std::int64_t cross = dpx * lbm::d2q9::ey[a] - dpy * lbm::d2q9::ex[a];
    if (cross != 0 || dn != 0) out.torque -= w * (double(cross) - 2.0 * double(dn) * (rx * ey - ry * ex));
  }
  return out;
}

}  // namespace lbdem::coupling
