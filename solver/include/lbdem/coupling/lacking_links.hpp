#pragma once
// The rest pressure on the links a disc lacks (eqs. 17–19 relative to the rest state). The
// momentum exchange δF = e_α (f̃_α + f_ᾱ) (eq. 17) carries the full pressure ρ c_s², not only
// its deviation: at rest each link gives 2 w_α ρ0 e_α. Over a body all of whose boundary links
// are present that part sums to zero exactly — for any node set S the links in e_α and in −e_α
// are equally many (|S| − |S ∩ (S + e_α)| each), and their positions differ along e_α only, so
// neither force nor torque (eqs. 18–19) remains. A disc whose solid nodes touch another body's,
// a wall's or the lattice's edge has no links there: the rest pressure on the rest of its
// surface then pushes it against the other solid with ρ0 c_s² times the length of the contact
// (measured in verification/dkt: two discs of 32 δx closing to a gap below 1 δx receive ±1.8
// lattice units, 90 buoyant weights, towards each other, and the squeeze flow that follows stops
// the run on the Mach bound). The continuum has no such force: the contact of two discs is a
// point. This struct restores the rest pressure on the lacking links, the load
//   F = −Σ_links 2 w_α ρ0 e_α,   T = −Σ_links (x_w − R) × 2 w_α ρ0 e_α   (ρ0 = 1),
// from integer sums per direction (link counts n_α and Σ (2 x_f + e_α) about a node next to
// R), combined as n_α − n_ᾱ and Σ_α − Σ_ᾱ before any rounding: for a disc with all its links
// both are 0 exactly and the load is +0.0, so runs without contacts stay bit for bit. Two
// touching discs get equal and opposite loads (the lacking links of one are the other's, reversed).
// Ladd's shell counts both sides' links: an inner link and the outer one at the same midpoint
// cancel, and where two interiors touch each disc lacks its outer links (coupling/README.md).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "lbdem/coupling/bodies.hpp"
#include "lbdem/lattice/geometry.hpp"

namespace lbdem::coupling {

/// What a lacking link would have carried (eq. 17 on the state of its fluid node):
///  - Rest: the fluid at rest, 2 w_α ρ0 e_α;
///  - Moving: the fluid moving with the disc's translation U, f^eq(ρ0, U) bounced by eq. (16):
///    δF = 2 w_α ρ0 e_α (1 + 4.5 (e_α·U)² − 1.5 U²) (the terms linear in U cancel);
///  - MovingWen: the same with Wen's −u_w (f̃_α − f_ᾱ) = −6 w_α ρ0 (e_α·U) U added to the force
///    (galilean_invariant/scheme.hpp; its torque over a whole disc is not 0, so it is not restored).
/// The factors are even in e_α and Wen's term is odd, so a direction and its opposite still
/// combine as n_α − n_ᾱ: a disc with all its links gets +0.0 in every model. Without Moving, two
/// touching discs moving with a uniform stream are pulled together with 0.131 ρ0 U² d
/// (non-shell and ladd_shell, CouplingSchemes.TouchingPairMovingWithTheStream).
enum class LackingModel { Rest, Moving, MovingWen };

class LackingLinks {
 public:
  /// Clears the sums for the bodies of `bodies` and takes its periodic box's lengths.
  void reset(const Bodies& bodies);
  /// Counts link `l` (a Solid link) of disc b.
  void add(const Bodies& bodies, int b, const lbm::BoundaryLink& l);
  /// Adds the counts of `other` (reset for the same bodies): the sums are integers, so counting
  /// the links in parts and merging them gives the sums of one pass, whatever the split.
  void merge(const LackingLinks& other);
  /// Whether the sums still hold for `bodies` over the same links: the same body list, and each
  /// counted disc's anchor still floor(R) (the fused exchange keeps them while the geometry is
  /// unchanged, coupler_links.cpp).
  bool anchors_hold(const Bodies& bodies) const {
    if (sums_.size() != std::size_t(bodies.size())) return false;
    for (std::size_t b = 0; b < sums_.size(); ++b) {
      const Sums& s = sums_[b];
      const Bodies::Body& o = bodies[int(b)];
      if (s.anchored && (int(std::floor(o.cx)) != s.ax || int(std::floor(o.cy)) != s.ay)) return false;
    }
    return true;
  }
  /// The load on disc b's lacking links in `model` (lattice units; zero for a wall).
  Load load(const Bodies& bodies, int b, LackingModel model = LackingModel::Rest) const;

 private:
  struct Sums {
    std::array<std::int64_t, 9> n{};         // links per direction α
    std::array<std::int64_t, 9> px{}, py{};  // Σ (2 (x_f − A) + e_α), A the anchor node
    int ax = 0, ay = 0;                      // the anchor: the node at floor(R)
    bool anchored = false;
  };
  std::vector<Sums> sums_;
  std::array<std::int64_t, 2> period_{};  // lattice nodes per periodic axis, 0 when not periodic
};

/// Inline: the fused link exchange calls it once per body link (coupler_links.cpp).
inline void LackingLinks::add(const Bodies& bodies, int b, const lbm::BoundaryLink& l) {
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

}  // namespace lbdem::coupling
