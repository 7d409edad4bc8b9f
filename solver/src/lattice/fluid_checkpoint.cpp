// The fluid's part of a checkpoint (lattice/fluid.hpp, io/checkpoint.hpp): the populations of
// both lattices, the geometry (flags, solid velocities, the fluid runs and boundary links in the
// order the incremental update left them, its versions and pending changes) and the step
// counts, so that a restarted run takes bit for bit the steps the uninterrupted one takes.
#include <concepts>
#include <type_traits>

#include "lbdem/core/archive.hpp"
#include "lbdem/lattice/engine.hpp"
#include "lbdem/lattice/fluid.hpp"

namespace lbdem::lbm {

// The padded structs field by field (core/archive.hpp): one function for the writer and the
// reader (A), the struct const for the writer.
template <class A, class L>
requires std::same_as<std::remove_const_t<L>, BoundaryLink>
static void archive_fields(A& a, L& l) {
  a.field(l.x), a.field(l.y), a.field(l.direction), a.field(l.target);
}
template <class A, class C>
requires std::same_as<std::remove_const_t<C>, Geometry::Change>
static void archive_fields(A& a, C& c) {
  a.field(c.node), a.field(c.before);
}

namespace {

void save_geometry(ArchiveWriter& w, const Geometry& g) {
  w.vector(g.flags);
  w.vector(g.solid_velocity);
  w.value(g.dirty);
  w.vector(g.runs);
  w.vector(g.row_runs);
  w.records(g.links);
  w.vector(g.row_links);
  w.records(g.wall_links);
  w.vector(g.row_wall_links);
  w.value(g.wall_version);
  w.vector(g.zou_he_nodes);
  w.value(g.fluid_nodes);
  w.value(g.version);
  w.value(g.incremental);
  w.records(g.changes);
  w.value(g.whole);
  w.vector(g.zone);
  w.value(g.shell_links);
}

void load_geometry(ArchiveReader& r, Geometry& g) {
  r.vector_of_size(g.flags, g.flags.size(), "node flags");
  r.vector_of_size(g.solid_velocity, g.solid_velocity.size(), "solid velocities");
  r.value(g.dirty);
  r.vector(g.runs);
  r.vector(g.row_runs);
  r.records(g.links);
  r.vector(g.row_links);
  r.records(g.wall_links);
  r.vector(g.row_wall_links);
  r.value(g.wall_version);
  r.vector(g.zou_he_nodes);
  r.value(g.fluid_nodes);
  r.value(g.version);
  r.value(g.incremental);
  r.records(g.changes);
  r.value(g.whole);
  r.vector(g.zone);
  r.value(g.shell_links);
  if (!g.zone.empty() && g.zone.size() != g.flags.size())
    throw CheckpointError("the checkpoint's zones do not match the lattice");
  if (g.shell_links > g.links.size()) throw CheckpointError("the checkpoint's shell-link count is corrupted");
  // The runs and links index the lattice: a corrupted entry must not reach the kernel.
  const auto inside = [&](int x, int y) { return x >= -1 && y >= -1 && x <= g.nx && y <= g.ny; };
  for (const auto& run : g.runs)
    if (!inside(run.x_begin, run.y) || !inside(run.x_end, run.y) || run.x_begin > run.x_end)
      throw CheckpointError("the checkpoint's fluid runs lie outside the lattice");
  for (const auto* list : {&g.links, &g.wall_links})
    for (const auto& l : *list)
      if (!g.inside(l.x, l.y) || l.direction < 0 || l.direction >= d2q9::Q || !inside(l.solid_x(), l.solid_y()))
        throw CheckpointError("the checkpoint's boundary links lie outside the lattice");
  for (const auto& z : g.zou_he_nodes)
    if (!g.inside(z.x, z.y)) throw CheckpointError("the checkpoint's Zou-He nodes lie outside the lattice");
  for (const auto& c : g.changes)
    if (c.node >= std::uint32_t(g.nx) * std::uint32_t(g.ny))
      throw CheckpointError("the checkpoint's geometry changes lie outside the lattice");
  // The row tables must cover every row (ny + 1 entries) and index inside their lists.
  const auto rows_ok = [&](const std::vector<int>& rows, std::size_t n) {
    if (g.dirty && rows.empty()) return true;
    if (rows.size() != std::size_t(g.ny) + 1) return false;
    for (std::size_t y = 0; y < rows.size(); ++y)
      if (rows[y] < 0 || std::size_t(rows[y]) > n || (y > 0 && rows[y] < rows[y - 1])) return false;
    return true;
  };
  if (!rows_ok(g.row_runs, g.runs.size()) || !rows_ok(g.row_links, g.links.size()) ||
      !rows_ok(g.row_wall_links, g.wall_links.size()))
    throw CheckpointError("the checkpoint's fluid row tables do not match the lattice");
}

}  // namespace

void Fluid::save(ArchiveWriter& w) const {
  w.value(steps_);
  save_geometry(w, impl_->geo);
  w.value(std::uint8_t(impl_->engine.index()));
  impl_->visit([&](const auto& engine) { engine.save(w); });
}

void Fluid::load(ArchiveReader& r) {
  r.value(steps_);
  load_geometry(r, impl_->geo);
  if (r.value<std::uint8_t>() != impl_->engine.index())
    throw CheckpointError("the checkpoint's fluid has another storage precision");
  impl_->visit([&](auto& engine) { engine.load(r); });
}

}  // namespace lbdem::lbm
