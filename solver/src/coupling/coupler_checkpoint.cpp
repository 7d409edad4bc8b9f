// The coupling's part of a checkpoint (coupling/coupler.hpp, io/checkpoint.hpp): what changes
// the next step's arithmetic — the force-averaging history (have_last, the last step's loads),
// the loads and link exchange of the last step, and the mapping's owners, stamps, solid list and
// bodies of the last map (the incremental map, mapping_band.cpp, starts from them). Scratch
// that the next map rebuilds before reading it (wanted owners, the touched list, the disc
// lookup grid) is not stored.
#include "lbdem/core/archive.hpp"
#include "lbdem/coupling/coupler.hpp"

namespace lbdem::coupling {

// A body (a shape tag beside doubles) field by field (core/archive.hpp).
template <class A, class B>
static void body_fields(A& a, B& b) {
  a.field(b.shape), a.field(b.particle), a.field(b.wall), a.field(b.cx), a.field(b.cy), a.field(b.ux);
  a.field(b.uy), a.field(b.omega), a.field(b.radius), a.field(b.nx), a.field(b.ny);
}
static void archive_fields(ArchiveWriter& a, const Bodies::Body& b) {
  body_fields(a, b);
}
static void archive_fields(ArchiveReader& a, Bodies::Body& b) {
  body_fields(a, b);
}

void Mapping::save(ArchiveWriter& w) const {
  w.vector(owner_);
  w.vector(stamp_);
  w.value(epoch_);
  w.vector(solid_nodes_);
  w.value(solid_list_valid_);
  w.records(last_);
  w.value(covered_);
  w.value(uncovered_);
  w.value(uncovered_far_);
  w.value(incremental_);
}

void Mapping::load(ArchiveReader& r) {
  r.vector_of_size(owner_, owner_.size(), "node owners");
  r.vector_of_size(stamp_, stamp_.size(), "mapping stamps");
  r.value(epoch_);
  r.vector(solid_nodes_);
  r.value(solid_list_valid_);
  r.records(last_);
  r.value(covered_);
  r.value(uncovered_);
  r.value(uncovered_far_);
  r.value(incremental_);
  const auto bodies = std::int32_t(last_.size());
  for (const std::int32_t o : owner_)
    if (o < kNone || o >= bodies) throw CheckpointError("the checkpoint's node owners name no body");
  for (const std::uint32_t n : solid_nodes_)
    if (n >= owner_.size()) throw CheckpointError("the checkpoint's solid nodes lie outside the lattice");
  for (const std::uint32_t s : stamp_)
    if (s > epoch_) throw CheckpointError("the checkpoint's mapping stamps are corrupted");
}

void Coupler::save(ArchiveWriter& w) const {
  w.value(have_last_);
  w.vector(link_loads_);
  w.vector(impulse_loads_);
  w.vector(last_loads_);
  w.value(boundary_force_);
  w.vector(exchange_.velocity);
  w.vector(exchange_.f_out);
  w.vector(exchange_.f_back);
  mapping_.save(w);
}

void Coupler::load(ArchiveReader& r, const dem::DemSystem& dem) {
  r.value(have_last_);
  r.vector_of_size(link_loads_, link_loads_.size(), "link loads");
  r.vector_of_size(impulse_loads_, impulse_loads_.size(), "impulse loads");
  r.vector_of_size(last_loads_, last_loads_.size(), "averaged loads");
  r.value(boundary_force_);
  r.vector(exchange_.velocity);
  r.vector(exchange_.f_out);
  r.vector(exchange_.f_back);
  mapping_.load(r);
  if (mapping_.saw_bodies() != std::size_t(bodies_.size()))
    throw CheckpointError("the checkpoint's mapping has another number of bodies");
  // The body list of the restored DEM state: the next map (always the first thing a step does
  // with it) takes it from the DEM again in any case.
  bodies_.update(dem);
  derive_link_owners();  // of the link list the fluid restored (its load() runs first)
}

}  // namespace lbdem::coupling
