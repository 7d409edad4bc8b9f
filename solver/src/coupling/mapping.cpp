// Bodies → solid nodes with the cover/uncover events: Aidun's impulses (eqs. 20–23) and the
// refill of uncovered nodes (coupling/mapping.hpp).
#include "lbdem/coupling/mapping.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

#include "lbdem/core/error.hpp"
#include "lbdem/lattice/d2q9.hpp"

namespace lbdem::coupling {

Mapping::Mapping(int nx, int ny) : nx_(nx), ny_(ny) {
  const std::size_t nodes = std::size_t(nx_) * std::size_t(ny_);
  owner_.assign(nodes, kNone);
  wanted_.assign(nodes, kNone);
  stamp_.assign(nodes, 0u);
}

void Mapping::mark(const Bodies& bodies, Bodies::Shape shape) {
  for (int b = 0; b < bodies.size(); ++b) {
    if (bodies[b].shape != shape) continue;
    bodies.for_each_covered(b, nx_, ny_, [&](int x, int y) {
      const std::size_t n = index(x, y);
      if (stamp_[n] == epoch_) return;  // a wall or a lower body has it
      stamp_[n] = epoch_;
      wanted_[n] = std::int32_t(b);
      touched_.push_back(std::uint32_t(n));
    });
  }
}

void Mapping::map(const Bodies& bodies, lbm::Fluid& fluid, bool aidun, std::vector<Load>& impulses,
                  std::int64_t step) {
  ++epoch_;
  if (epoch_ == 0) {  // wrapped: clear the stamps once every 2³² maps
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    epoch_ = 1;
  }
  touched_.clear();
  const bool full = !(incremental_ && mark_band(bodies));
  if (full) {
    quiet_.clear();            // the margins start again with the next incremental map
    if (!solid_list_valid_) {  // after incremental maps: the solid list in node order
      solid_nodes_.clear();
      for (std::size_t n = 0; n < owner_.size(); ++n)
        if (owner_[n] != kNone) solid_nodes_.push_back(std::uint32_t(n));
      solid_list_valid_ = true;
    }
    mark(bodies, Bodies::Shape::HalfPlane);  // walls win
    if (solid_discs_) mark(bodies, Bodies::Shape::Disc);
    unmark_stale();
  } else {
    // Node order: each body's impulses then sum its nodes in the order of the full path
    // (row-major within its own marking, covers before uncovers), bit for bit.
    std::sort(touched_.begin(), touched_.end());
    solid_list_valid_ = false;
  }
  remember(bodies);
  events(bodies, fluid, aidun, impulses, step, full);
}

void Mapping::unmark_stale() {
  // Nodes owned before but not wanted now: the old solid list, unstamped entries.
  for (const std::uint32_t n : solid_nodes_)
    if (stamp_[n] != epoch_) {
      stamp_[n] = epoch_;
      wanted_[n] = kNone;
      touched_.push_back(n);
    }
}

void Mapping::events(const Bodies& bodies, lbm::Fluid& fluid, bool aidun, std::vector<Load>& impulses,
                     std::int64_t step, bool full) {
  std::fill(impulses.begin(), impulses.end(), Load{});
  covered_ = uncovered_ = uncovered_far_ = 0;
  auto node_place = [](int x, int y) {
    std::ostringstream place;
    place << "node (" << x << ", " << y << ")";
    return place.str();
  };
  // With interior discs (Ladd's shell) a node a disc owns is fluid: what is not a wall's node.
  auto fluid_owner = [&](std::int32_t b) {
    return b == kNone || (interior_discs_ && bodies[b].shape == Bodies::Shape::Disc);
  };
  // Covers and body-to-body hand-overs first, then uncovers.
  uncovered_nodes_.clear();
  changed_nodes_.clear();
  if (full) solid_nodes_.clear();
  for (const std::uint32_t n : touched_) {
    const std::int32_t before = owner_[n], after = wanted_[n];
    const int x = int(n % std::uint32_t(nx_)), y = int(n / std::uint32_t(nx_));
    if (full && after != kNone) solid_nodes_.push_back(n);
    if (before == after) continue;
    changed_nodes_.push_back(n);
    if (fluid_owner(before) && fluid_owner(after)) {
      // Ladd's shell: the node stays fluid and keeps its populations; only its zone changes.
      fluid.set_zone(x, y, after == kNone ? 0 : after + 1);
      after == kNone ? ++uncovered_ : ++covered_;
      owner_[n] = after;
      continue;
    }
    if (fluid_owner(after)) {  // a wall leaves the node (after: none, or an interior disc)
      uncovered_nodes_.push_back(n);
      continue;
    }
    const Vec u_body = bodies.velocity(after, x, y);
    if (fluid_owner(before)) {
      // eq. (20): the covered node's fluid momentum ρu goes to the body.
      if (aidun) {
        const double rho = fluid.density(x, y);
        const Vec u = fluid.velocity(x, y);
        bodies.add(impulses[std::size_t(after)], after, rho * u[0], rho * u[1], x, y);
      }
      try {
        if (before != kNone) fluid.set_zone(x, y, 0);  // a wall covers a disc's interior node
        fluid.set_solid(x, y, true, u_body);
      } catch (const std::invalid_argument&) {
        const int particle = bodies[after].particle;
        throw NumericalError(step, node_place(x, y),
                             particle >= 0
                                 ? "particle " + std::to_string(particle) + " covers a Zou-He boundary node"
                                 : "a wall covers a Zou-He boundary node");
      }
      ++covered_;
    } else {
      fluid.set_solid_velocity(x, y, u_body);  // handed from one body to another
    }
    owner_[n] = after;
  }
  // Uncovered nodes. ρ̄ averages the neighbours that were fluid before this map: owner_ of an
  // uncovered node still names the body that left until the refill is done (the others hold
  // stale populations).
  for (const std::uint32_t n : uncovered_nodes_) {
    const int x = int(n % std::uint32_t(nx_)), y = int(n / std::uint32_t(nx_));
    fluid.set_solid(x, y, false);
  }
  for (const std::uint32_t n : uncovered_nodes_) {
    const int x = int(n % std::uint32_t(nx_)), y = int(n / std::uint32_t(nx_));
    const int left = owner_[n];
    const bool far = bodies.distance_outside(left, x, y) > kFarUncover;
    double rho_sum = 0.0, ux_sum = 0.0, uy_sum = 0.0;
    int count = 0;
    const dem::PeriodicBox& box = bodies.box();  // neighbours across a periodic side of the discs
    for (int i = 1; i < lbm::d2q9::Q; ++i) {
      int xx = x + lbm::d2q9::ex[i], yy = y + lbm::d2q9::ey[i];
      if (box.periodic[0]) xx = xx < 0 ? xx + nx_ : (xx >= nx_ ? xx - nx_ : xx);
      if (box.periodic[1]) yy = yy < 0 ? yy + ny_ : (yy >= ny_ ? yy - ny_ : yy);
      if (xx < 0 || yy < 0 || xx >= nx_ || yy >= ny_ || !fluid_owner(owner_[index(xx, yy)])) continue;
      rho_sum += fluid.density(xx, yy);
      if (far) {
        const Vec u = fluid.velocity(xx, yy);
        ux_sum += u[0];
        uy_sum += u[1];
      }
      ++count;
    }
    const double rho = count > 0 ? rho_sum / count : 1.0;
    if (far) {
      // Far uncover (mapping.hpp): the neighbours' mean velocity, no impulse.
      const Vec u_mean = count > 0 ? Vec{ux_sum / count, uy_sum / count} : Vec{0.0, 0.0};
      fluid.set_equilibrium(x, y, rho, u_mean);
      ++uncovered_far_;
      ++uncovered_;
      continue;
    }
    const Vec u_w = bodies.velocity(left, x, y);
    // Refill f^eq(ρ̄, u_w); eq. (22): that momentum is taken from the body that left.
    fluid.set_equilibrium(x, y, rho, u_w);
    if (aidun) bodies.add(impulses[std::size_t(left)], left, -rho * u_w[0], -rho * u_w[1], x, y);
    ++uncovered_;
  }
  for (const std::uint32_t n : uncovered_nodes_) {
    owner_[n] = wanted_[n];  // kNone, or with interior discs the disc whose zone the node joins
    if (wanted_[n] != kNone)
      fluid.set_zone(int(n % std::uint32_t(nx_)), int(n / std::uint32_t(nx_)), wanted_[n] + 1);
  }
}

void Mapping::release(const std::vector<std::int32_t>& new_index, lbm::Fluid& fluid,
                      const dem::PeriodicBox& box) {
  std::vector<std::uint32_t> freed;
  for (std::size_t n = 0; n < owner_.size(); ++n)
    if (owner_[n] != kNone && new_index[std::size_t(owner_[n])] < 0) freed.push_back(std::uint32_t(n));
  const auto freed_count = std::int64_t(freed.size());
  if (interior_discs_ && !last_.empty()) {
    // Ladd's shell: the removed discs' nodes are fluid already and keep their populations; they
    // join the open fluid, and every survivor's zone follows its new index.
    for (std::size_t n = 0; n < owner_.size(); ++n) {
      const std::int32_t o = owner_[n];
      if (o == kNone || last_[std::size_t(o)].shape != Bodies::Shape::Disc) continue;
      const std::int32_t now = new_index[std::size_t(o)];
      fluid.set_zone(int(n % std::uint32_t(nx_)), int(n / std::uint32_t(nx_)), now < 0 ? 0 : now + 1);
    }
    std::vector<std::uint32_t> walls;
    for (const std::uint32_t n : freed)
      if (last_[std::size_t(owner_[n])].shape != Bodies::Shape::Disc) walls.push_back(n);
    freed.swap(walls);  // only a removed wall's nodes (none today) need the refill below
  }
  // As for the uncovers of events(): flags first, then ρ̄ over the neighbours that were fluid.
  for (const std::uint32_t n : freed)
    fluid.set_solid(int(n % std::uint32_t(nx_)), int(n / std::uint32_t(nx_)), false);
  for (const std::uint32_t n : freed) {
    const int x = int(n % std::uint32_t(nx_)), y = int(n / std::uint32_t(nx_));
    double rho_sum = 0.0;
    int count = 0;
    for (int i = 1; i < lbm::d2q9::Q; ++i) {
      int xx = x + lbm::d2q9::ex[i], yy = y + lbm::d2q9::ey[i];
      if (box.periodic[0]) xx = (xx + nx_) % nx_;
      if (box.periodic[1]) yy = (yy + ny_) % ny_;
      if (xx < 0 || yy < 0 || xx >= nx_ || yy >= ny_ || owner_[index(xx, yy)] != kNone) continue;
      rho_sum += fluid.density(xx, yy);
      ++count;
    }
    fluid.set_equilibrium(x, y, count > 0 ? rho_sum / count : 1.0, Vec{0.0, 0.0});
  }
  for (const std::uint32_t n : freed) owner_[n] = kNone;
  for (auto& o : owner_)
    if (o != kNone) o = new_index[std::size_t(o)];
  released_ = freed_count;
  last_.clear();  // the next map is full (mark_band needs the same body list)
  quiet_.clear();
  solid_list_valid_ = false;  // ... and takes the solid list from owner_
}

}  // namespace lbdem::coupling
