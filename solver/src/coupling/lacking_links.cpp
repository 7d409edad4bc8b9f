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

void LackingLinks::merge(const LackingLinks& other) {
  for (std::size_t b = 0; b < sums_.size() && b < other.sums_.size(); ++b) {
    const Sums& o = other.sums_[b];
    if (!o.anchored) continue;
    Sums& s = sums_[b];
    s.ax = o.ax, s.ay = o.ay, s.anchored = true;  // the same anchor, floor(R), in every part
    for (std::size_t a = 0; a < s.n.size(); ++a) s.n[a] += o.n[a], s.px[a] += o.px[a], s.py[a] += o.py[a];
  }
}

Load LackingLinks::load(const Bodies& bodies, int b, LackingModel model) const {
  const Bodies::Body& o = bodies[b];
  if (o.shape != Bodies::Shape::Disc || std::size_t(b) >= sums_.size()) return {};
  const Sums& s = sums_[std::size_t(b)];
  if (!s.anchored) return {};
  const double rx = o.cx - s.ax, ry = o.cy - s.ay;  // R − A
  const bool moving = model != LackingModel::Rest, wen = model == LackingModel::MovingWen;
  const double ux = moving ? o.ux : 0.0, uy = moving ? o.uy : 0.0, u2 = ux * ux + uy * uy;
  Load out;
  // Directions α = 1..4 with their opposites ᾱ = α + 4 (e_ᾱ = −e_α); ρ0 = 1.
  for (int a = 1; a <= 4; ++a) {
    const int c = lbm::d2q9::opposite[a];
    const std::int64_t dn = s.n[std::size_t(a)] - s.n[std::size_t(c)];
    const std::int64_t dpx = s.px[std::size_t(a)] - s.px[std::size_t(c)];
    const std::int64_t dpy = s.py[std::size_t(a)] - s.py[std::size_t(c)];
    if (dn == 0 && dpx == 0 && dpy == 0) continue;  // both sums 0: this direction adds nothing
    const double ex = lbm::d2q9::ex[a], ey = lbm::d2q9::ey[a], w = lbm::d2q9::w[a];
    const double eu = ex * ux + ey * uy;
    const double g = moving ? 1.0 + 4.5 * eu * eu - 1.5 * u2 : 1.0;  // the model's factor (header)
    if (dn != 0) {
      out.fx -= 2.0 * w * g * double(dn) * ex;
      out.fy -= 2.0 * w * g * double(dn) * ey;
    }
    // (x_w − R) × e_α summed with the doubled arm 2(x_w − A) − 2(R − A): the integer part
    // (dpx, dpy) × e_α first, exact.
    const std::int64_t cross = dpx * lbm::d2q9::ey[a] - dpy * lbm::d2q9::ex[a];
    out.torque -= w * g * (double(cross) - 2.0 * double(dn) * (rx * ey - ry * ex));
    // Wen's term, −6 w (e_α·U) U per α link and the opposite per ᾱ link: its force over all
    // links of a disc is 0 (n_α = n_ᾱ), its torque is not (the two links of a lattice line sit
    // at different points, and U is not along the line), so only the force is restored.
    if (wen && eu != 0.0 && dn != 0) {
      out.fx += 6.0 * w * eu * ux * double(dn);
      out.fy += 6.0 * w * eu * uy * double(dn);
    }
  }
  return out;
}

}  // namespace lbdem::coupling
