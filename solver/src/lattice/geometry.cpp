// The fluid's geometry: flags, fluid runs and the boundary-link list (lattice/geometry.hpp).
#include "lbdem/lattice/geometry.hpp"

#include "lbdem/boundary/halo.hpp"

namespace lbdem::lbm {

Geometry::Geometry(const FluidParams& p) : nx(p.nx), ny(p.ny) {
  flags.assign(static_cast<std::size_t>(nx + 2) * (ny + 2), kFluid);
  solid_velocity.assign(flags.size(), Vec{0.0, 0.0});
  mark_halo(*this, p.boundaries);
  const auto& b = p.boundaries;
  for (int y = 0; y < ny; ++y) {
    if (is_zou_he(b[kXMin].type)) flags[id(0, y)] = kZouHe;
    if (is_zou_he(b[kXMax].type)) flags[id(nx - 1, y)] = kZouHe;
  }
  for (int x = 0; x < nx; ++x) {
    if (is_zou_he(b[kYMin].type)) flags[id(x, 0)] = kZouHe;
    if (is_zou_he(b[kYMax].type)) flags[id(x, ny - 1)] = kZouHe;
  }
}

int Geometry::zou_he_side(int x, int y, const FluidParams& p) const {
  const auto& b = p.boundaries;
  if (x == 0 && is_zou_he(b[kXMin].type)) return kXMin;
  if (x == nx - 1 && is_zou_he(b[kXMax].type)) return kXMax;
  if (y == 0 && is_zou_he(b[kYMin].type)) return kYMin;
  return kYMax;
}

// Out of the node loop of rebuild(), which then stays a plain flag scan (most nodes have no
// solid neighbour).
[[gnu::noinline]] void Geometry::add_link(int x, int y, int a) {
  const int sx = x + d2q9::ex[a], sy = y + d2q9::ey[a];
  if (!zone.empty() && !link_into_solid(sx, sy)) {  // a shell between two fluid nodes
    links.push_back({x, y, a, LinkTarget::Shell});
    return;
  }
  if (wall_target(sx, sy)) {
    wall_links.push_back({x, y, a, LinkTarget::DomainWall});
    return;
  }
  links.push_back({x, y, a, LinkTarget::Solid});  // across a side too: bodies_across
}

void Geometry::set_zone(int x, int y, std::int32_t z) {
  if (zone.empty()) {
    if (z == 0) return;
    zone.assign(flags.size(), 0);
    whole = true;  // the scans test zones from now on
  }
  std::int32_t& now = zone[id(x, y)];
  if (now == z) return;
  // A zone enters the links of the node and its neighbours as a flag does (update()); the flag
  // itself is unchanged.
  changes.push_back({std::uint32_t(x) + std::uint32_t(nx) * std::uint32_t(y), flag(x, y)});
  now = z;
  dirty = true;
}

void Geometry::set_flag(int x, int y, std::uint8_t f) {
  std::uint8_t& now = flags[id(x, y)];
  if (now == f) return;
  changes.push_back({std::uint32_t(x) + std::uint32_t(nx) * std::uint32_t(y), now});
  now = f;
  dirty = true;
}

void Geometry::rebuild(const FluidParams& p) {
  if (incremental && !whole)
    update();
  else
    rebuild_all(p);
  shell_links = 0;
  if (!zone.empty())
    for (const BoundaryLink& l : links) shell_links += l.target == LinkTarget::Shell;
  changes.clear();
  whole = false;
  ++version;
  dirty = false;
}

void Geometry::add_node_links(int x, int y, bool walls) {
  if (!fluid_like(x, y)) return;
  for (int a = 1; a < d2q9::Q; ++a)
    if (is_link(x, y, a) && wall_target(x + d2q9::ex[a], y + d2q9::ey[a]) == walls) add_link(x, y, a);
}

void Geometry::add_row_runs(int y) {
  int x = 0;
  while (x < nx) {
    while (x < nx && flag(x, y) != kFluid) ++x;
    const int begin = x;
    while (x < nx && flag(x, y) == kFluid) ++x;
    if (x > begin) runs.push_back({y, begin, x});
  }
}

void Geometry::rebuild_all(const FluidParams& p) {
  runs.clear();
  row_runs.assign(static_cast<std::size_t>(ny) + 1, 0);
  row_links.assign(static_cast<std::size_t>(ny) + 1, 0);
  row_wall_links.assign(static_cast<std::size_t>(ny) + 1, 0);
  links.clear();
  wall_links.clear();
  zou_he_nodes.clear();
  fluid_nodes = 0;
  for (int y = 0; y < ny; ++y) {
    row_runs[y] = static_cast<int>(runs.size());
    row_links[y] = static_cast<int>(links.size());
    row_wall_links[y] = static_cast<int>(wall_links.size());
    add_row_runs(y);
    for (int xx = 0; xx < nx; ++xx) {
      if (!fluid_like(xx, y)) continue;
      ++fluid_nodes;
      if (flag(xx, y) == kZouHe) zou_he_nodes.push_back({xx, y, zou_he_side(xx, y, p)});
      if (zone.empty()) {
        for (int a = 1; a < d2q9::Q; ++a)
          if (link_into_solid(xx + d2q9::ex[a], y + d2q9::ey[a])) add_link(xx, y, a);
      } else {
        for (int a = 1; a < d2q9::Q; ++a)
          if (is_link(xx, y, a)) add_link(xx, y, a);
      }
    }
  }
  row_runs[ny] = static_cast<int>(runs.size());
  row_links[ny] = static_cast<int>(links.size());
  row_wall_links[ny] = static_cast<int>(wall_links.size());
  ++wall_version;
  // update() swaps each list with its scratch copy and refills it: give the scratch the lists'
  // size (and some) and touch it now, in this one-off full rebuild, so that the first update
  // does not grow it and fault its pages in (measured: 74 ms once, in the sand-production scene
  // at the paper's resolution, against 0.8 ms for the updates after it).
  old_links_.assign(links.size() + links.size() / 4 + 64, BoundaryLink{});
  old_links_.clear();
  old_wall_links_.assign(wall_links.size() + 64, BoundaryLink{});
  old_wall_links_.clear();
  old_runs_.assign(runs.size() + runs.size() / 4 + 64, FluidRun{});
  old_runs_.clear();
}

const std::vector<BoundaryLink>& Geometry::current_links(const FluidParams& p) {
  if (dirty) rebuild(p);
  return links;
}

const std::vector<BoundaryLink>& Geometry::current_wall_links(const FluidParams& p) {
  if (dirty) rebuild(p);
  return wall_links;
}

}  // namespace lbdem::lbm
