// The incremental map (coupling/mapping.hpp): the nodes whose owner can have changed since the
// last map are those where some body's shape test changed, i.e. the band the body swept — per
// row of a disc the symmetric difference of its old and new covered interval, for an
// axis-aligned wall the rows (columns) between its old and new plane. Those nodes are tested
// again against every body that can cover them (the walls, then the discs of the node's cell
// in index order: walls win, then the lower body), the rule of the full marking. A disc that
// straddles a periodic side, or went across one, has its old and new wrapped boxes tested again.
// A creeping disc (a loading's grains: the sand scene's change 0.8 nodes a step in all) is not
// tested at all while it stays within its margin: the least distance of a node from its circle,
// taken where its nodes were last tested. Closer than that to the old centre, the new circle
// leaves every node on the side it was (exact: the margin has 1e-9 δx taken off for the
// rounding of the shape test, values ~1e2), so no node changed.
#include <algorithm>
#include <cmath>

#include "lbdem/coupling/mapping.hpp"

namespace lbdem::coupling {

namespace {
bool same_place(const Bodies::Body& a, const Bodies::Body& b) {
  return a.cx == b.cx && a.cy == b.cy && a.radius == b.radius && a.nx == b.nx && a.ny == b.ny;
}

// A disc whose centre moved by more than half a period on a periodic axis went across a side.
bool crossed(const dem::PeriodicBox& box, const Bodies::Body& a, const Bodies::Body& b) {
  return (box.periodic[0] && std::abs(a.cx - b.cx) > 0.5 * box.length[0]) ||
         (box.periodic[1] && std::abs(a.cy - b.cy) > 0.5 * box.length[1]);
}
}  // namespace

double Mapping::margin(const Bodies::Body& o) const {
  // Per row the nodes nearest the circle are the interval's ends and their outer neighbours
  // (|x − R| is monotone on each side of the centre), or the two nodes beside the centre in a
  // row the disc does not reach; rows beyond r + 1 are farther than 1, the cap.
  double m = 1.0;
  auto near = [&](int x, int y) {
    if (x < 0 || x >= nx_) return;
    m = std::min(m, std::abs(std::hypot(x - o.cx, y - o.cy) - o.radius));
  };
  const int y0 = std::max(0, int(std::floor(o.cy - o.radius)) - 1);
  const int y1 = std::min(ny_ - 1, int(std::ceil(o.cy + o.radius)) + 1);
  for (int y = y0; y <= y1; ++y) {
    int a, e;
    Bodies::disc_row(o, y, nx_, a, e);
    if (a > e) {
      near(int(std::floor(o.cx)), y), near(int(std::floor(o.cx)) + 1, y);
    } else {
      near(a - 1, y), near(a, y), near(e, y), near(e + 1, y);
    }
  }
  return m - 1e-9;
}

void Mapping::retest_box(const Bodies& bodies, const Bodies::Body& o) {
  int xs[4], ys[4];
  bodies.spans(0, nx_, int(std::ceil(o.cx - o.radius)), int(std::floor(o.cx + o.radius)), xs);
  bodies.spans(1, ny_, int(std::ceil(o.cy - o.radius)), int(std::floor(o.cy + o.radius)), ys);
  for (int sy = 0; sy < 4; sy += 2)
    for (int y = ys[sy]; y <= ys[sy + 1]; ++y)
      for (int sx = 0; sx < 4; sx += 2) retest_span(bodies, y, xs[sx], xs[sx + 1]);
}

void Mapping::remember(const Bodies& bodies) {
  last_.resize(std::size_t(bodies.size()));
  for (int b = 0; b < bodies.size(); ++b) last_[std::size_t(b)] = bodies[b];
}

void Mapping::index_discs(const Bodies& bodies) {
  cells_x_ = (nx_ + kCell - 1) / kCell;
  cells_y_ = (ny_ + kCell - 1) / kCell;
  cell_start_.assign(std::size_t(cells_x_) * std::size_t(cells_y_) + 1, 0);
  // Two passes (count, then fill) over the cells each disc's box meets.
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
      cell_discs_.resize(std::size_t(cell_start_.back()));
    }
    std::vector<int> fill(pass == 1 ? cell_start_.begin() : cell_start_.end(), cell_start_.end());
    for (int b = 0; b < bodies.size(); ++b) {
      const Bodies::Body& o = bodies[b];
      if (o.shape != Bodies::Shape::Disc || !solid_discs_) continue;
      // The disc's box of nodes, wrapped across periodic sides (at most two spans per axis).
      int xs[4], ys[4];
      bodies.spans(0, nx_, int(std::ceil(o.cx - o.radius)), int(std::floor(o.cx + o.radius)), xs);
      bodies.spans(1, ny_, int(std::ceil(o.cy - o.radius)), int(std::floor(o.cy + o.radius)), ys);
      for (int sy = 0; sy < 4; sy += 2)
        for (int sx = 0; sx < 4; sx += 2) {
          const int x0 = xs[sx], x1 = xs[sx + 1], y0 = ys[sy], y1 = ys[sy + 1];
          if (x0 > x1 || y0 > y1) continue;
          for (int cy = y0 / kCell; cy <= y1 / kCell; ++cy)
            for (int cx = x0 / kCell; cx <= x1 / kCell; ++cx) {
              const std::size_t c = std::size_t(cx) + std::size_t(cells_x_) * std::size_t(cy);
              if (pass == 0)
                ++cell_start_[c + 1];
              else
                cell_discs_[std::size_t(fill[c]++)] = b;
            }
        }
    }
  }
}

void Mapping::retest(const Bodies& bodies, int x, int y) {
  const std::size_t n = index(x, y);
  if (stamp_[n] == epoch_) return;
  stamp_[n] = epoch_;
  touched_.push_back(std::uint32_t(n));
  for (const int w : walls_)
    if (bodies.covers(w, x, y, nx_, ny_)) {
      wanted_[n] = w;
      return;
    }
  const std::size_t c = std::size_t(x / kCell) + std::size_t(cells_x_) * std::size_t(y / kCell);
  for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
    if (bodies.covers(cell_discs_[std::size_t(k)], x, y, nx_, ny_)) {
      wanted_[n] = cell_discs_[std::size_t(k)];
      return;
    }
  wanted_[n] = kNone;
}

void Mapping::retest_span(const Bodies& bodies, int y, int x0, int x1) {
  for (int x = std::max(0, x0); x <= std::min(nx_ - 1, x1); ++x) retest(bodies, x, y);
}

bool Mapping::mark_band(const Bodies& bodies) {
  if (last_.size() != std::size_t(bodies.size())) return false;
  walls_.clear();
  for (int b = 0; b < bodies.size(); ++b) {
    const Bodies::Body &o = bodies[b], &l = last_[std::size_t(b)];
    if (o.shape != Bodies::Shape::HalfPlane) continue;
    walls_.push_back(b);
    const bool oblique = o.nx != 0.0 && o.ny != 0.0;
    if (o.nx != l.nx || o.ny != l.ny || (oblique && !same_place(o, l))) return false;
  }
  index_discs(bodies);
  quiet_.resize(std::size_t(bodies.size()));  // none yet after a restart (the margins are 0)
  for (int b = 0; b < bodies.size(); ++b) {
    const Bodies::Body &o = bodies[b], &l = last_[std::size_t(b)];
    if (same_place(o, l) || (o.shape == Bodies::Shape::Disc && !solid_discs_)) continue;
    Quiet& q = quiet_[std::size_t(b)];
    if (q.margin > 0.0 && o.radius == q.radius && std::hypot(o.cx - q.cx, o.cy - q.cy) < q.margin) continue;
    q.margin = 0.0;
    if (o.shape == Bodies::Shape::HalfPlane) {
      // The rows (columns) between the old and the new plane, one more each side.
      const bool rows = o.nx == 0.0;
      const double a = rows ? std::min(o.cy, l.cy) : std::min(o.cx, l.cx);
      const double e = rows ? std::max(o.cy, l.cy) : std::max(o.cx, l.cx);
      const int lim = rows ? ny_ - 1 : nx_ - 1;
      for (int k = std::max(0, int(std::floor(a)) - 1); k <= std::min(lim, int(std::ceil(e)) + 1); ++k) {
        if (rows)
          retest_span(bodies, k, 0, nx_ - 1);
        else
          for (int y = 0; y < ny_; ++y) retest(bodies, k, y);
      }
      continue;
    }
    if (bodies.straddles(o) || bodies.straddles(l) || crossed(bodies.box(), o, l)) {
      // Across a periodic side: the old and the new box, wrapped, tested again whole.
      retest_box(bodies, l);
      retest_box(bodies, o);
      continue;
    }
    // Creeping (moved less than kCreep since the last map): its margin for the coming maps.
    if (std::hypot(o.cx - l.cx, o.cy - l.cy) < kCreep) q = {o.cx, o.cy, o.radius, margin(o)};
    const int y0 = std::max(0, int(std::floor(std::min(o.cy - o.radius, l.cy - l.radius))));
    const int y1 = std::min(ny_ - 1, int(std::ceil(std::max(o.cy + o.radius, l.cy + l.radius))));
    for (int y = y0; y <= y1; ++y) {
      int a0, a1, b0, b1;
      Bodies::disc_row(l, y, nx_, a0, a1);
      Bodies::disc_row(o, y, nx_, b0, b1);
      // The symmetric difference of the two intervals (a superset when they are disjoint:
      // testing a node again that did not change is harmless).
      if (a0 > a1) {
        retest_span(bodies, y, b0, b1);
      } else if (b0 > b1) {
        retest_span(bodies, y, a0, a1);
      } else {
        retest_span(bodies, y, std::min(a0, b0), std::max(a0, b0) - 1);
        retest_span(bodies, y, std::min(a1, b1) + 1, std::max(a1, b1));
      }
    }
  }
  return true;
}

}  // namespace lbdem::coupling
