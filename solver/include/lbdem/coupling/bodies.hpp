#pragma once
// The bodies the fluid sees (SPEC.md §1.4), shared by every coupling scheme: discs of the
// hydraulic radius and the DEM walls that bound the fluid (a half plane each), in lattice index
// coordinates (node (x, y) at (x, y)). Each body is a rigid motion u(x) = U + ω × (x − R)
// (SPEC.md §1.4; a wall has ω = 0) with a shape test, and gathers force and torque (x − R) × δF
// about R (eqs. 18–19, 21, 23) — the same three operations for discs and walls alike.
// On the periodic axes of the DEM (dem/periodic_box.hpp) the lattice is a torus for the discs:
// x − R is the minimum image (offset()), and a disc straddling a side covers its nodes on both
// sides; a disc that straddles nothing runs the arithmetic it runs without periodicity.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "lbdem/dem/dem_system.hpp"
#include "lbdem/dem/periodic_box.hpp"
#include "lbdem/lattice/params.hpp"
#include "lbdem/units/units.hpp"

namespace lbdem::coupling {

using Vec = lbm::Vec;

/// Force and torque on one body, lattice units (per unit depth: ρ0 δx³/δt² and × δx).
struct Load {
  double fx = 0.0, fy = 0.0, torque = 0.0;
};
/// to += add, component by component.
inline void add_load(Load& to, const Load& add) {
  to.fx += add.fx;
  to.fy += add.fy;
  to.torque += add.torque;
}

/// What the coupler needs of the bodies beyond the DEM state, from the caller (SI).
struct BodySetup {
  std::vector<double> hydraulic_radius;  // per DEM particle: r_h = hydraulic_radius_ratio × r [m]
  std::vector<bool> bounds_fluid;        // per DEM wall: the wall is a body for the fluid
};

class Bodies {
 public:
  enum class Shape : std::uint8_t { Disc, HalfPlane };
  struct Body {
    Shape shape;
    int particle;           // DEM particle index of a disc, −1 for a wall
    int wall;               // DEM wall index of a half plane, −1 for a disc
    double cx = 0, cy = 0;  // R: the disc centre, or a point of the wall plane
    double ux = 0, uy = 0, omega = 0;
    double radius = 0;      // disc: hydraulic radius
    double nx = 0, ny = 0;  // half plane: unit normal pointing into the sample
  };

  /// Discs first (body i is DEM particle i), then the walls that bound the fluid, in DEM order.
  /// On the DEM's periodic axes the discs wrap over the nx × ny lattice.
  Bodies(const BodySetup& setup, const dem::DemSystem& dem, const Units& units, int nx = 0, int ny = 0);

  /// Positions and velocities of the current DEM state.
  void update(const dem::DemSystem& dem);

  int size() const { return static_cast<int>(bodies_.size()); }
  const Body& operator[](int b) const { return bodies_[std::size_t(b)]; }

  /// x − R from body b to the point (px, py) (lattice units, |x − R| below a period): for a disc
  /// the minimum image on the periodic axes (dem/periodic_box.hpp), else the plain difference.
  /// The one offset every shape test, velocity, torque arm and overlap of a disc goes through.
  Vec offset(int b, double px, double py) const { return offset(bodies_[std::size_t(b)], px, py); }
  Vec offset(const Body& o, double px, double py) const {
    if (o.shape != Shape::Disc) return {px - o.cx, py - o.cy};
    return {box_.image(0, px - o.cx), box_.image(1, py - o.cy)};
  }

  /// u = U + ω × (x − R) at the point (px, py), ω along +z. The products are fused with their
  /// sums explicitly (one rounding), so that the result does not depend on how the compiler
  /// vectorises a caller's loop.
  Vec velocity(int b, double px, double py) const { return velocity(bodies_[std::size_t(b)], px, py); }
  /// The same for a copy of a body (a loop over one body's links keeps it in registers).
  Vec velocity(const Body& o, double px, double py) const { return velocity_at(o, offset(o, px, py)); }
  /// The same at the offset d = x − R already taken (offset()).
  static Vec velocity_at(const Body& o, const Vec& d) {
    return {std::fma(-o.omega, d[1], o.ux), std::fma(o.omega, d[0], o.uy)};
  }

  /// Signed distance of (px, py) from body b's surface, positive outside: |x − R| − r_h for a
  /// disc, (x − p)·n for a wall (lattice units).
  double distance_outside(int b, double px, double py) const {
    const Body& o = bodies_[std::size_t(b)];
    if (o.shape == Shape::Disc) {
      const Vec d = offset(o, px, py);
      return std::hypot(d[0], d[1]) - o.radius;
    }
    return (px - o.cx) * o.nx + (py - o.cy) * o.ny;
  }

  /// The lattice's periodic axes for the discs (lengths nx, ny) — the DEM's periodic axes.
  const dem::PeriodicBox& box() const { return box_; }
  /// Whether disc o's box of nodes crosses a periodic side (it then covers nodes on both).
  bool straddles(const Body& o) const {
    if (o.shape != Shape::Disc) return false;
    return (box_.periodic[0] && (o.cx - o.radius < 0.0 || o.cx + o.radius > box_.length[0] - 1.0)) ||
           (box_.periodic[1] && (o.cy - o.radius < 0.0 || o.cy + o.radius > box_.length[1] - 1.0));
  }
  /// The node indices lo .. hi of an axis of n nodes as at most two ascending spans
  /// [s[0], s[1]], [s[2], s[3]] (empty when s[0] > s[1]): clipped to the lattice on a closed axis,
  /// wrapped on a periodic one (hi − lo < n), the wrapped part first (node order).
  void spans(int axis, int n, int lo, int hi, int (&s)[4]) const;

  /// Calls f(x, y) for every node of the nx × ny lattice that body b covers: a node whose
  /// centre lies strictly inside the disc, or strictly beyond the wall plane ((x − p)·n < 0).
  template <class F>
  void for_each_covered(int b, int nx, int ny, F&& f) const;

  /// Whether body b covers node (x, y) of the nx × ny lattice: the test of for_each_covered,
  /// bit for bit.
  bool covers(int b, int x, int y, int nx, int ny) const;
  /// A disc's covered nodes of row y: x0 .. x1 (empty when x0 > x1), those of for_each_covered,
  /// for a disc that does not straddle a periodic side.
  static void disc_row(const Body& o, int y, int nx, int& x0, int& x1);

  /// The solid fraction ε ∈ [0, 1] of node (x, y) for the partially saturated method
  /// (coupling/psm/scheme.hpp): the exact area of body b inside the node's cell
  /// [x − ½, x + ½] × [y − ½, y + ½] (bodies.cpp: circle–rectangle area in closed form). For a
  /// half plane the exact fraction of an axis-aligned wall; an oblique wall gives the shape
  /// test's 0 or 1. The offset x − R is the minimum image, as in the shape test.
  double overlap(int b, int x, int y) const;
  /// The area of the disc of radius r at the origin inside [x0, x1] × [y0, y1] (unit cell).
  static double disc_cell_area(double r, double x0, double x1, double y0, double y1);

  /// Adds the force (fx, fy), acting at (px, py), and its torque about R to `load`.
  void add(Load& load, int b, double fx, double fy, double px, double py) const {
    add(load, bodies_[std::size_t(b)], fx, fy, px, py);
  }
  void add(Load& load, const Body& o, double fx, double fy, double px, double py) const {
    const Load t = term(o, fx, fy, px, py);
    load.fx += t.fx;
    load.fy += t.fy;
    load.torque += t.torque;
  }
  /// What add() adds: (fx, fy) and their torque about disc b's centre.
  Load term(int b, double fx, double fy, double px, double py) const {
    return term(bodies_[std::size_t(b)], fx, fy, px, py);
  }
  Load term(const Body& o, double fx, double fy, double px, double py) const {
    return term_at(offset(o, px, py), fx, fy);  // the torque arm x_w − R, minimum image
  }
  /// The same with the arm d = x − R already taken (offset()).
  static Load term_at(const Vec& d, double fx, double fy) {
    return {fx, fy, std::fma(d[0], fy, -(d[1] * fx))};  // fused as velocity()
  }

 private:
  // A straddling disc, both tests: the minimum-image offset of every node of its wrapped box.
  bool covers_across(const Body& o, int x, int y) const {
    const Vec d = offset(o, x, y);
    return d[0] * d[0] + d[1] * d[1] < o.radius * o.radius;
  }
  template <class F>
  void for_each_covered_across(const Body& o, int nx, int ny, F&& f) const;

  Units units_;
  dem::PeriodicBox box_;  // in lattice index units
  std::vector<Body> bodies_;
};

inline bool Bodies::covers(int b, int x, int y, int nx, int ny) const {
  const Body& o = bodies_[std::size_t(b)];
  if (o.shape == Shape::Disc) {
    if (straddles(o)) return covers_across(o, x, y);
    const double r = o.radius, r2 = r * r;
    if (x < std::max(0, int(std::ceil(o.cx - r))) || x > std::min(nx - 1, int(std::floor(o.cx + r))) ||
        y < std::max(0, int(std::ceil(o.cy - r))) || y > std::min(ny - 1, int(std::floor(o.cy + r))))
      return false;
    const double dx = x - o.cx, dy = y - o.cy;
    return dx * dx + dy * dy < r2;
  }
  if (o.nx == 0.0) {
    if (o.ny > 0 ? y > int(std::ceil(o.cy)) - 1 : y < int(std::floor(o.cy)) + 1) return false;
  } else if (o.ny == 0.0) {
    if (o.nx > 0 ? x > int(std::ceil(o.cx)) - 1 : x < int(std::floor(o.cx)) + 1) return false;
  }
  return (x - o.cx) * o.nx + (y - o.cy) * o.ny < 0.0;
}

template <class F>
void Bodies::for_each_covered(int b, int nx, int ny, F&& f) const {
  const Body& o = bodies_[std::size_t(b)];
  if (o.shape == Shape::Disc) {
    if (straddles(o)) {
      for_each_covered_across(o, nx, ny, f);
      return;
    }
    const double r = o.radius, r2 = r * r;
    const int x0 = std::max(0, int(std::ceil(o.cx - r))), x1 = std::min(nx - 1, int(std::floor(o.cx + r)));
    const int y0 = std::max(0, int(std::ceil(o.cy - r))), y1 = std::min(ny - 1, int(std::floor(o.cy + r)));
    for (int y = y0; y <= y1; ++y) {
      const double dy = y - o.cy;
      for (int x = x0; x <= x1; ++x) {
        const double dx = x - o.cx;
        if (dx * dx + dy * dy < r2) f(x, y);
      }
    }
    return;
  }
  int x0 = 0, x1 = nx - 1, y0 = 0, y1 = ny - 1;
  // Axis-aligned walls: only the rows (columns) beyond the plane are visited.
  if (o.nx == 0.0) {
    if (o.ny > 0)
      y1 = std::min(y1, int(std::ceil(o.cy)) - 1);
    else
      y0 = std::max(y0, int(std::floor(o.cy)) + 1);
  } else if (o.ny == 0.0) {
    if (o.nx > 0)
      x1 = std::min(x1, int(std::ceil(o.cx)) - 1);
    else
      x0 = std::max(x0, int(std::floor(o.cx)) + 1);
  }
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((x - o.cx) * o.nx + (y - o.cy) * o.ny < 0.0) f(x, y);
}

// Rows, then nodes within a row, in node order (as the plain marking visits its box), so that
// the full and the incremental map sum a body's events in the same order.
template <class F>
void Bodies::for_each_covered_across(const Body& o, int nx, int ny, F&& f) const {
  const double r = o.radius;
  int ys[4], xs[4];
  spans(1, ny, int(std::ceil(o.cy - r)), int(std::floor(o.cy + r)), ys);
  spans(0, nx, int(std::ceil(o.cx - r)), int(std::floor(o.cx + r)), xs);
  for (int a = 0; a < 4; a += 2)
    for (int y = ys[a]; y <= ys[a + 1]; ++y)
      for (int c = 0; c < 4; c += 2)
        for (int x = xs[c]; x <= xs[c + 1]; ++x)
          if (covers_across(o, x, y)) f(x, y);
}

}  // namespace lbdem::coupling
