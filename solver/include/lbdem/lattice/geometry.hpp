#pragma once
// The fluid's geometry (SPEC.md §1.1, §5): which node is fluid, solid, Zou–He or halo, the runs
// of fluid nodes the fast kernel sweeps, and the boundary-link list — every link x_f → x_f + e_α
// from a fluid node into a solid node, domain walls (the solid halo) and bodies (solid nodes
// inside the domain) alike. The links are where eq. (16) acts (boundary/bounce_back.hpp) and
// where a coupling scheme takes its momentum exchange (eq. 17, coupling/README.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lbdem/lattice/d2q9.hpp"
#include "lbdem/lattice/params.hpp"
#include "lbdem/lattice/stream_collide.hpp"

namespace lbdem::lbm {

/// Node flags; the reference kernel (stream_collide.hpp) reads 0, 1 and 2 by value.
enum NodeFlag : std::uint8_t { kFluid = 0, kSolid = 1, kZouHe = 2, kPeriodicHalo = 3, kOpenHalo = 4 };

inline bool is_zou_he(BoundaryType t) {
  return t == BoundaryType::Velocity || t == BoundaryType::Pressure;
}

/// What a boundary link points into: a bounce-back side of the box (the halo), a solid node
/// inside the domain (a body of the coupling, or a node set solid by hand), or — Ladd's shell
/// (coupling/ladd_shell/) — a fluid node of another zone: both ends are fluid and stream and
/// collide, the link is the body's surface between them, and each direction is a link of its
/// own (the outer one into the body, the inner one out of it).
enum class LinkTarget : std::uint8_t { DomainWall, Solid, Shell };

/// A link from fluid node (x, y) along e_direction into a solid node, tagged with its target.
/// 16 bytes: the coupled step reads its body links several times per step (issue 11). The
/// velocity stored for the solid node is Geometry::link_velocity: for a domain wall the velocity
/// of its side (the halo rule, boundary/halo.hpp), for a solid node the one given to
/// Fluid::set_solid.
struct BoundaryLink {
  int x, y;
  int direction;  // α, pointing from the fluid node into the solid node
  LinkTarget target;
  int solid_x() const { return x + d2q9::ex[direction]; }
  int solid_y() const { return y + d2q9::ey[direction]; }
};
static_assert(sizeof(BoundaryLink) == 16);

/// Geometry shared by both precisions: node flags and solid velocities on the halo-padded grid
/// (index x + 1 + (nx + 2)(y + 1)), and what is derived from them by rebuild().
struct Geometry {
  int nx, ny;
  std::vector<std::uint8_t> flags;
  std::vector<Vec> solid_velocity;
  bool dirty = true;
  // derived
  std::vector<FluidRun> runs;
  std::vector<int> row_runs;
  // The boundary links in two lists, each in row-major order of the fluid node (then by
  // direction): `links` into the solids inside the domain and across periodic sides (Solid,
  // Shell: the bodies of the coupling, whose links change as they move), `wall_links` into the
  // domain's bounce-back sides (DomainWall: fixed unless a node next to a side changes). The
  // coupling exchanges on `links` only; the walls keep the plain fluid's copy in the kernel,
  // so a coupled step costs what its bodies' links cost, not the box's (issue 11).
  std::vector<BoundaryLink> links;
  std::vector<int> row_links;  // the links of row y: row_links[y] .. row_links[y + 1]
  std::vector<BoundaryLink> wall_links;
  std::vector<int> row_wall_links;
  struct ZouHeNode {
    int x, y, side;
  };
  std::vector<ZouHeNode> zou_he_nodes;
  std::size_t fluid_nodes = 0;
  std::uint64_t version = 0;  // incremented by every rebuild and every change of a solid velocity
  std::uint64_t wall_version = 0;  // incremented whenever wall_links change
  /// Update only what the changed nodes touch (geometry_update.cpp); false: always the full
  /// rebuild, the plain reference path the update is tested against.
  bool incremental = true;
  struct Change {
    std::uint32_t node;  // x + nx y inside the domain
    std::uint8_t before;
  };
  std::vector<Change> changes;  // flag changes since the last rebuild (valid when !whole)
  bool whole = true;            // a full rebuild is due (first build, or changes not recorded)
  // Periodic axes across which bodies are seen (Fluid::set_periodic_bodies): a solid node at one
  // edge is the neighbour of the fluid at the opposite edge, and that link is listed, tagged
  // Solid. Its bounce-back writes the halo slot the fluid node streams from (after the halo
  // copy), its velocity is the solid node's. Off: the periodic halo is never a link.
  std::array<bool, 2> bodies_across{false, false};
  // Zones (Fluid::set_zone): per node 0 (the open fluid) or the body whose interior fluid the
  // node is (Ladd's shell). A link between two fluid nodes of different zones is a Shell link.
  // Empty (the default): no zones, no Shell links, and the scans test nothing more.
  std::vector<std::int32_t> zone;
  std::size_t shell_links = 0;  // of `links`, counted by rebuild()

  explicit Geometry(const FluidParams& p);

  std::size_t id(int x, int y) const {
    return static_cast<std::size_t>(x + 1) +
           static_cast<std::size_t>(nx + 2) * static_cast<std::size_t>(y + 1);
  }
  std::uint8_t flag(int x, int y) const { return flags[id(x, y)]; }
  bool fluid_like(int x, int y) const { return flag(x, y) == kFluid || flag(x, y) == kZouHe; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < nx && y < ny; }
  /// (x, y), or across an enabled periodic side its image inside the domain (bodies_across).
  void wrap_across(int& x, int& y) const {
    if (bodies_across[0]) x = x < 0 ? x + nx : (x >= nx ? x - nx : x);
    if (bodies_across[1]) y = y < 0 ? y + ny : (y >= ny ? y - ny : y);
  }
  /// The velocity stored for the solid node of link l (zero across a shell).
  Vec link_velocity(const BoundaryLink& l) const {
    if (l.target == LinkTarget::Shell) return Vec{0.0, 0.0};
    return solid_velocity[solid_id(l.solid_x(), l.solid_y())];
  }
  /// Index of the node whose solid velocity a link into (sx, sy) carries.
  std::size_t solid_id(int sx, int sy) const {
    wrap_across(sx, sy);
    return id(sx, sy);
  }
  /// Whether a link from a fluid node into (sx, sy) is a boundary link.
  bool link_into_solid(int sx, int sy) const {
    const std::uint8_t f = flag(sx, sy);
    if (f == kSolid) return true;
    if (f != kPeriodicHalo || !(bodies_across[0] || bodies_across[1])) return false;
    wrap_across(sx, sy);
    return inside(sx, sy) && flag(sx, sy) == kSolid;
  }

  /// Whether the link from fluid node (x, y) to (sx, sy) crosses a shell: (sx, sy), or across
  /// an enabled periodic side its image, is a fluid node of another zone (zones enabled).
  bool crosses_shell(int x, int y, int sx, int sy) const {
    if (!inside(sx, sy)) {
      if (flag(sx, sy) != kPeriodicHalo) return false;
      wrap_across(sx, sy);
      if (!inside(sx, sy)) return false;
    }
    return fluid_like(sx, sy) && zone[id(x, y)] != zone[id(sx, sy)];
  }
  /// Whether the link from fluid node (x, y) along e_a is a boundary link (any target).
  bool is_link(int x, int y, int a) const {
    const int sx = x + d2q9::ex[a], sy = y + d2q9::ey[a];
    return link_into_solid(sx, sy) || (!zone.empty() && crosses_shell(x, y, sx, sy));
  }
  /// Whether a boundary link into (sx, sy) is a domain wall's: a solid halo node (a link into
  /// the periodic halo is a body's image, bodies_across).
  bool wall_target(int sx, int sy) const { return !inside(sx, sy) && flag(sx, sy) != kPeriodicHalo; }
  /// Sets the zone of (x, y) inside the domain (enabling zones), recording the change.
  void set_zone(int x, int y, std::int32_t z);

  /// The side of the Zou–He node (x, y).
  int zou_he_side(int x, int y, const FluidParams& p) const;
  /// Sets the flag of (x, y) inside the domain, recording the change for update().
  void set_flag(int x, int y, std::uint8_t f);
  /// Fluid runs, boundary links and Zou–He nodes from the flags: update() when only recorded
  /// changes happened since the last rebuild and `incremental`, else rebuild_all().
  void rebuild(const FluidParams& p);
  /// The reference: everything from a scan of the whole lattice.
  void rebuild_all(const FluidParams& p);
  /// The same result from the recorded changes: the runs of the rows with a changed node, the
  /// links of the changed nodes and their neighbours, the rest copied (geometry_update.cpp).
  void update();
  /// The body links (`links`), rebuilt if the flags changed.
  const std::vector<BoundaryLink>& current_links(const FluidParams& p);
  /// The domain walls' links, rebuilt if the flags changed.
  const std::vector<BoundaryLink>& current_wall_links(const FluidParams& p);

 private:
  void add_link(int x, int y, int a);
  // update()'s scratch: the lists before the update, and the nodes it touches (edge_nodes_:
  // those on the domain's edge, the only ones with wall links).
  std::vector<FluidRun> old_runs_;
  std::vector<BoundaryLink> old_links_, old_wall_links_;  // each list its own scratch
  std::vector<int> old_row_runs_, old_row_links_, old_row_wall_links_, rows_;
  std::vector<std::uint32_t> nodes_, edge_nodes_;
  /// The links of (x, y) of one list: the domain walls' (walls) or the bodies'.
  void add_node_links(int x, int y, bool walls);
  void merge_links(std::vector<BoundaryLink>& list, std::vector<int>& row_index, std::vector<BoundaryLink>& old,
                   std::vector<int>& old_index, const std::vector<std::uint32_t>& nodes, bool walls);
  void add_row_runs(int y);
};

}  // namespace lbdem::lbm
