#pragma once
// The mapping of bodies onto the lattice (SPEC.md §1.4, paper §2.3), shared by every coupling
// scheme: which node is solid and which body owns it, and the events of a node changing side.
//  - Ownership: walls win over discs, the lower body over the higher (bodies.hpp order).
//  - Cover: a fluid node that becomes solid gives its momentum ρu to the body (Aidun et al.
//    1998, paper eq. 20; torque eq. 21).
//  - Uncover: a node that becomes fluid is refilled with f^eq(ρ̄, u_w), ρ̄ the mean density of
//    its neighbours that were fluid, u_w the velocity of the body that left; that momentum is
//    taken from the body (eqs. 22–23). The impulses only with aidun_correction; the refill always.
//  - Far uncover: a node uncovered farther than one link (√2 δx) from the surface of the body
//    that left is not a node the body's motion just released: the body moved several δx while
//    the fluid was not mapped (a frozen stage). U + ω × (x − R) extrapolated there is no fluid
//    velocity (it reached Mach 1, sand_findings.md §2), so the node is refilled with f^eq(ρ̄, ū),
//    ū the mean velocity of its neighbours that were fluid (at rest when there are none), and no
//    impulse: the body gave that node no momentum.
//  - Hand-over: a node passing from one body to another takes the new body's velocity.
// Incremental (default): a node changes owner only where some body's shape test changed, so
// only the band each body swept since the last map is tested again (mapping_band.cpp), with
// the events in node order; the full marking of every body is the reference it is tested
// against (bitwise the same owners, events, impulses and fluid).
#include <cstdint>
#include <vector>

#include "lbdem/coupling/bodies.hpp"
#include "lbdem/lattice/fluid.hpp"

namespace lbdem::coupling {

class Mapping {
 public:
  static constexpr std::int32_t kNone = -1;  // owner of a fluid node

  Mapping(int nx, int ny);

  /// Bodies at their current state → solid nodes of `fluid`; the Aidun impulses of the events
  /// into `impulses` (one per body, reset first). `step` names the step in error messages.
  void map(const Bodies& bodies, lbm::Fluid& fluid, bool aidun, std::vector<Load>& impulses,
           std::int64_t step);

  /// Bodies removed from the list (an excavation, dem/removal.cpp): `new_index[b]` is body b's
  /// index in the new list, or −1 when it is gone. A node a removed body owned becomes fluid,
  /// refilled at rest with f^eq(ρ̄, 0), ρ̄ the mean density of its fluid neighbours (1 with
  /// none): the fluid did not hold that body's motion, so it gets no velocity and no impulse.
  /// Survivors' nodes are renumbered; the next map is a full one.
  void release(const std::vector<std::int32_t>& new_index, lbm::Fluid& fluid, const dem::PeriodicBox& box);
  /// The nodes the last release() refilled.
  std::int64_t released() const { return released_; }

  /// false: every map marks all bodies again (the plain reference path).
  void set_incremental(bool on) { incremental_ = on; }
  /// false: only the walls make solid nodes; the discs are left to the partially saturated
  /// method's solid fraction (coupling/solid_fraction.hpp). Set before the first map.
  void set_solid_discs(bool on) { solid_discs_ = on; }
  /// true: Ladd's shell (coupling/ladd_shell/scheme.hpp). Discs own their nodes as usual but
  /// do not make them solid: a node a disc covers stays fluid in the disc's zone
  /// (Fluid::set_zone, zone = body + 1), with no refill and no impulse when it changes side;
  /// walls stay solid with their events. Set before the first map.
  void set_interior_discs(bool on) { interior_discs_ = on; }
  /// Checkpoint (io/checkpoint.hpp; coupling/coupler_checkpoint.cpp): owners, stamps, the
  /// solid list and the bodies of the last map (what the next incremental map starts from).
  void save(ArchiveWriter& w) const;
  void load(ArchiveReader& r);
  std::size_t saw_bodies() const { return last_.size(); }

  /// The body owning node (x, y) inside the lattice, or kNone.
  std::int32_t owner(int x, int y) const { return owner_[index(x, y)]; }
  /// Fetches owner(x, y)'s line ahead of its read (the per-link loops read the owners in link
  /// order: scattered within three rows, which the hardware prefetchers do not follow). Forced
  /// inline: a prefetch-only function out of line can be deleted (boundary/bounce_back.hpp).
  [[gnu::always_inline]] void prefetch_owner(int x, int y) const {
#if defined(__GNUC__)
    __builtin_prefetch(owner_.data() + index(x, y));
#else
    (void)x, (void)y;
#endif
  }
  /// The nodes whose owner the last map changed (covered, uncovered, handed over, a zone
  /// changed).
  const std::vector<std::uint32_t>& changed_nodes() const {
    return changed_nodes_;
  }
  std::int64_t covered() const {
    return covered_;
  }
  std::int64_t uncovered() const {
    return uncovered_;
  }
  /// Of uncovered(): the far uncovers of the last map (refilled from their neighbours).
  std::int64_t uncovered_far() const {
    return uncovered_far_;
  }

  /// A node uncovered farther than this from the surface of its body is a far uncover (δx).
  static constexpr double kFarUncover = 1.4142135623730951;  // one diagonal link

 private:
  std::size_t index(int x, int y) const {
    return std::size_t(x) + std::size_t(nx_) * std::size_t(y);
  }
  void mark(const Bodies& bodies, Bodies::Shape shape);
  void unmark_stale();
  void events(const Bodies& bodies, lbm::Fluid& fluid, bool aidun, std::vector<Load>& impulses,
              std::int64_t step, bool full);
  // mapping_band.cpp: the nodes of the swept bands into touched_ with their wanted owner;
  // false when the band is not known (first map, a wall turned or an oblique wall moved).
  bool mark_band(const Bodies& bodies);
  void index_discs(const Bodies& bodies);
  void retest(const Bodies& bodies, int x, int y);
  void retest_span(const Bodies& bodies, int y, int x0, int x1);
  void retest_box(const Bodies& bodies, const Bodies::Body& o);  // o's box, wrapped
  void remember(const Bodies& bodies);
  double margin(const Bodies::Body& o) const;  // least distance of a node from o's circle, capped at 1

  int nx_, ny_;
  std::vector<std::int32_t> owner_;   // per node: kNone or the owning body
  std::vector<std::int32_t> wanted_;  // owner wanted by this map (valid where stamp_ == epoch_)
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
  std::vector<std::uint32_t> touched_;      // nodes owned before or wanted now
  std::vector<std::uint32_t> solid_nodes_;  // nodes owned after the last map
  std::vector<std::uint32_t> uncovered_nodes_;
  std::vector<std::uint32_t> changed_nodes_;
  std::int64_t covered_ = 0, uncovered_ = 0, uncovered_far_ = 0, released_ = 0;
  bool incremental_ = true;
  bool solid_discs_ = true;
  bool interior_discs_ = false;
  bool solid_list_valid_ = true;    // solid_nodes_ is kept by the full path only
  std::vector<Bodies::Body> last_;  // the bodies as the last map saw them
  std::vector<int> walls_;          // body indices of the half planes
  // mapping_band.cpp: a creeping disc's centre and radius where its nodes were last tested, and
  // its margin there (0: none, the disc is tested whenever it moves).
  struct Quiet {
    double cx = 0.0, cy = 0.0, radius = 0.0, margin = 0.0;
  };
  std::vector<Quiet> quiet_;
  static constexpr double kCreep = 0.05;  // δx per map: a disc slower than this gets a margin
  static constexpr int kCell = 32;        // the disc lookup grid: cells of kCell × kCell nodes
  int cells_x_ = 0, cells_y_ = 0;
  std::vector<int> cell_start_, cell_discs_;  // discs whose box meets cell c, ascending
};

}  // namespace lbdem::coupling
