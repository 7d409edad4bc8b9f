// The coupled step around the fluid step: map, link velocities, momentum exchange of the chosen
// scheme, loads into the DEM (coupling/coupler.hpp).
#include "lbdem/coupling/coupler.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "lbdem/core/error.hpp"
#include "lbdem/coupling/schemes.hpp"
#include "lbdem/lattice/d2q9.hpp"

namespace lbdem::coupling {

Coupler::~Coupler() {
  fluid_.set_link_exchange(nullptr);
  fluid_.set_partial_saturation(nullptr);
}

Coupler::Coupler(const CouplingParams& params, const BodySetup& bodies, const BackgroundPressure& background,
                 const Units& units, lbm::Fluid& fluid, const dem::DemSystem& dem)
    : fluid_(fluid),
      units_(units),
      params_(params),
      background_(background),
      bodies_(bodies, dem, units, fluid.nx(), fluid.ny()),
      mapping_(fluid.nx(), fluid.ny()),
      solid_fraction_(fluid.nx(), fluid.ny()) {
  // A periodic DEM axis is a periodic fluid axis (scene/periodicity.hpp): discs straddle it.
  if (bodies_.box().any()) fluid_.set_periodic_bodies(bodies_.box().periodic);
  const bool registered = Schemes::with(params_.scheme, [&](auto scheme) {
    using S = decltype(scheme);
    partially_saturated_ = S::needs_solid_fraction;
    interior_fluid_ = S::keeps_interior_fluid;
    lacking_model_ = S::lacking_model;
    collect_ = &Coupler::collect<S>;
  });
  if (!registered)
    throw SceneError("/coupling/scheme", "the coupling scheme is not registered in this build (available: " +
                                             Schemes::names() + ")");
  if (partially_saturated_) {
    mapping_.set_solid_discs(false);
    partial_.linear_weighting = params.psm_weighting == PsmWeighting::Linear;
    fluid_.set_partial_saturation(&partial_);
  }
  if (interior_fluid_) mapping_.set_interior_discs(true);
  set_bodies(bodies, dem);
  // The batch link exchange: map() writes u_w per link, the fluid step returns both
  // populations per link, apply() sums them per body.
  exchange_.reference_density = params.wall_density == WallDensity::Reference;
  fluid_.set_link_exchange(&exchange_);
}

void Coupler::set_bodies(const BodySetup& bodies, const dem::DemSystem& dem) {
  bodies_ = Bodies(bodies, dem, units_, fluid_.nx(), fluid_.ny());
  // psm: the body force on the solid part of a cell reaches the disc through node_force
  // (coupling/psm/scheme.hpp), so the background load is the buoyancy alone.
  background_loads_ =
      background_pressure_loads(background_, bodies.hydraulic_radius, units_, !partially_saturated_);
  buoyancy_loads_ = background_pressure_loads(background_, bodies.hydraulic_radius, units_, false);
  // The buoyancy is in the reduced mass m − ρf V (scene/make_dem.cpp) with Ladd's shell and with
  // psm's interior fluid subtracted, and the body force reaches the disc through its interior
  // fluid (coupling/ladd_shell/scheme.hpp) or through node_force (psm): neither load applies.
  if (subtracts_interior_fluid(params_)) {
    std::fill(background_loads_.begin(), background_loads_.end(), Load{});
    std::fill(buoyancy_loads_.begin(), buoyancy_loads_.end(), Load{});
  }
  const auto n = std::size_t(bodies_.size());
  link_loads_.assign(n, Load{});
  impulse_loads_.assign(n, Load{});
  owners_version_ = kNoVersion;  // the body indices may have changed with the same geometry
  last_loads_.assign(dem.size(), Load{});
  have_last_ = false;
}

void Coupler::remove_bodies(const std::vector<std::uint8_t>& removed, const BodySetup& bodies,
                            const dem::DemSystem& dem) {
  // Body order (bodies.hpp): the discs (body i = disc i), then the walls that bound the fluid.
  std::vector<std::int32_t> new_index(std::size_t(bodies_.size()), -1);
  std::int32_t next = 0;
  for (int b = 0; b < bodies_.size(); ++b) {
    const int i = bodies_[b].particle;
    if (i < 0 || !removed[std::size_t(i)]) new_index[std::size_t(b)] = next++;
  }
  mapping_.release(new_index, fluid_, bodies_.box());
  set_bodies(bodies, dem);
  start(dem);  // the survivors' interior fluid (Ladd) keeps its state
}

std::array<int, 2> Coupler::solid_node(const lbm::BoundaryLink& l) const {
  // A link across a periodic side points at the halo; its solid node is the image inside.
  int x = l.solid_x(), y = l.solid_y();
  if (x < 0) x += fluid_.nx();
  if (x >= fluid_.nx()) x -= fluid_.nx();
  if (y < 0) y += fluid_.ny();
  if (y >= fluid_.ny()) y -= fluid_.ny();
  return {x, y};
}

int Coupler::owner_of(const lbm::BoundaryLink& l) const {
  const auto [x, y] = solid_node(l);
  return mapping_.owner(x, y);
}

inline std::int32_t Coupler::link_owner(const lbm::BoundaryLink& l) const {
  if (l.target == lbm::LinkTarget::Shell) {
    // The body whose surface the population meets first: the one it starts inside (an inner
    // link), else the one it enters (an outer link).
    const std::int32_t inside = mapping_.owner(l.x, l.y);
    if (inside != Mapping::kNone) return inside;
  }
  return std::max(kNoBody, std::int32_t(owner_of(l)));
}

void Coupler::initialise(const dem::DemSystem& dem) {
  start(dem);
  if (interior_fluid_) {
    // Ladd's shell: the interior fluid starts in the body's rigid motion, f^eq(ρ, U + ω × (x − R))
    // at each node's own density (as a refill would, eqs. 22 without the impulse). Left as it
    // was, a disc at rest in a stream would first brake the stream it encloses, a spurious load
    // of ρ V u spread over the interior's relaxation (measured +16 % on the mean drag of
    // coupling_schemes' Galilean case over 300 steps).
    for (int y = 0; y < fluid_.ny(); ++y)
      for (int x = 0; x < fluid_.nx(); ++x) {
        const std::int32_t b = mapping_.owner(x, y);
        if (b == Mapping::kNone || bodies_[b].shape != Bodies::Shape::Disc) continue;
        fluid_.set_equilibrium(x, y, fluid_.density(x, y), bodies_.velocity(b, x, y));
      }
  }
}

void Coupler::start(const dem::DemSystem& dem) {
  map(dem, 0);
  std::fill(impulse_loads_.begin(), impulse_loads_.end(), Load{});
  have_last_ = false;
}

void Coupler::map(const dem::DemSystem& dem, std::int64_t step) {
  bodies_.update(dem);
  mapping_.map(bodies_, fluid_, params_.aidun_correction, impulse_loads_, step);
  if (partially_saturated_) solid_fraction_.map(bodies_, fluid_, partial_);
  // u_w of every body link of the current geometry (boundary_links() rebuilds it after the
  // events), for eq. (16) in the coming fluid step, and its owner for collect (link_owner_).
  // The domain walls' links are not in the list: the fluid bounces them back itself.
  const std::vector<lbm::BoundaryLink>& links = fluid_.boundary_links();
  const std::uint64_t version = fluid_.geometry_version();
  // The owners of an unchanged geometry are the last map's (a creeping packing: the sand
  // scene's grains change 0.8 nodes per step, bench_coupling), so only u_w is derived again.
  const bool owners_known = owners_version_ == version && link_owner_.size() == links.size();
  exchange_.velocity.resize(links.size());
  link_owner_.resize(links.size());
  const auto n = static_cast<std::ptrdiff_t>(links.size());
  auto link_point = [](const lbm::BoundaryLink& l) {  // x_w, the link's midpoint
    return Vec{l.x + 0.5 * lbm::d2q9::ex[l.direction], l.y + 0.5 * lbm::d2q9::ey[l.direction]};
  };
  if (owners_known) {
    // Run by run (derive_runs), the body's state in registers. (Links of no body: u_w = 0; the
    // fluid's solids inside the domain are the mapping's, so there are none.)
    const auto runs = static_cast<std::ptrdiff_t>(run_body_.size());
    for (std::int32_t k = 0; k < run_start_.front(); ++k) exchange_.velocity[std::size_t(k)] = Vec{0.0, 0.0};
#pragma omp parallel for schedule(static) if (n > 16384)
    for (std::ptrdiff_t r = 0; r < runs; ++r) {
      const Bodies::Body o = bodies_[run_body_[std::size_t(r)]];
      for (std::int32_t k = run_start_[std::size_t(r)]; k < run_start_[std::size_t(r) + 1]; ++k) {
        const Vec x = link_point(links[std::size_t(k)]);
        exchange_.velocity[std::size_t(k)] =
            link_owner_[std::size_t(k)] == kNoBody ? Vec{0.0, 0.0} : bodies_.velocity(o, x[0], x[1]);
      }
    }
  } else {
    // The owner map is read 32 links ahead (a thread's links are one contiguous block): without
    // it the read of the owner missed the cache, 61 % of this loop's samples (sand scene).
    constexpr std::ptrdiff_t kAhead = 32;
#pragma omp parallel for schedule(static) if (n > 16384)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      if (k + kAhead < n) {
        const auto [x, y] = solid_node(links[std::size_t(k + kAhead)]);
        mapping_.prefetch_owner(x, y);
      }
      const lbm::BoundaryLink& l = links[std::size_t(k)];
      const std::int32_t b = link_owner(l);
      link_owner_[std::size_t(k)] = b;
      const Vec x = link_point(l);
      exchange_.velocity[std::size_t(k)] = b == kNoBody ? Vec{0.0, 0.0} : bodies_.velocity(b, x[0], x[1]);
    }
  }
  if (!owners_known) derive_runs();
  owners_version_ = version;
  // The walls' populations as the coming step will bounce them back (after the refills).
  if (track_boundary_force_) fluid_.wall_link_populations(wall_exchange_);
}

void Coupler::derive_link_owners() {
  const std::vector<lbm::BoundaryLink>& links = fluid_.boundary_links();
  link_owner_.resize(links.size());
  for (std::size_t k = 0; k < links.size(); ++k) link_owner_[k] = link_owner(links[k]);
  derive_runs();
  owners_version_ = fluid_.geometry_version();
}

void Coupler::derive_runs() {
  // A run starts at each link whose body is not the body of the last link that has one.
  run_start_.clear();
  run_body_.clear();
  std::int32_t run = kNoBody;
  for (std::size_t k = 0; k < link_owner_.size(); ++k) {
    const std::int32_t b = link_owner_[k];
    if (b == kNoBody || b == run) continue;
    run_start_.push_back(std::int32_t(k));
    run_body_.push_back(b);
    run = b;
  }
  run_start_.push_back(std::int32_t(link_owner_.size()));
}

template <class S>
void Coupler::collect_serial(const std::vector<lbm::BoundaryLink>& links) {
  std::fill(link_loads_.begin(), link_loads_.end(), Load{});
  Load sum{};
  int run = kNoBody;  // the body of the run `sum` holds
  for (std::size_t k = 0; k < links.size(); ++k) {
    const lbm::BoundaryLink& l = links[k];
    const Vec f = S::link_force(l.direction, exchange_.velocity[k], exchange_.f_out[k], exchange_.f_back[k]);
    const int b = link_owner(l);
    if (b < 0) continue;
    if (b != run) {
      if (run >= 0) add_load(link_loads_[std::size_t(run)], sum);
      run = b;
      sum = Load{};
    }
    lacking_.add(bodies_, b, l);
    bodies_.add(sum, b, f[0], f[1], l.x + 0.5 * lbm::d2q9::ex[l.direction],
                l.y + 0.5 * lbm::d2q9::ey[l.direction]);
  }
  if (run >= 0) add_load(link_loads_[std::size_t(run)], sum);
}

template <class S>
void Coupler::collect_by_owner(const std::vector<lbm::BoundaryLink>& links) {
  // collect_serial's adds in its order, bit for bit, over the owners and runs map() found (no
  // lookup per link). The runs are independent: each is summed by one thread in registers (a
  // body's links come in runs: those of one fluid node, of one side of a disc in a row, 4 links
  // a run on the sand scene), then the runs' sums are added per body in link order, serially.
  // The lacking-link counts are integers (order-free), one part per thread, merged.
  if (run_start_.empty() || std::size_t(run_start_.back()) != links.size())
    throw std::logic_error("Coupler::collect: the runs were not derived for the current link list");
  const auto runs = static_cast<std::ptrdiff_t>(run_body_.size());
  run_sum_.resize(run_body_.size());
  const bool parallel = links.size() > 16384;
  lacking_parts_.resize(std::size_t(parallel ? omp_get_max_threads() : 1));
  // All reset here, not by their threads: a team smaller than the maximum leaves parts unused,
  // and those must merge as zeros, not as an earlier step's counts.
  for (LackingLinks& part : lacking_parts_) part.reset(bodies_);
#pragma omp parallel if (parallel)
  {
    LackingLinks& mine = lacking_parts_[std::size_t(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::ptrdiff_t r = 0; r < runs; ++r) {
      const std::int32_t b = run_body_[std::size_t(r)];
      const Bodies::Body o = bodies_[b];
      Load sum{};
      for (std::int32_t k = run_start_[std::size_t(r)]; k < run_start_[std::size_t(r) + 1]; ++k) {
        if (link_owner_[std::size_t(k)] == kNoBody) continue;
        const lbm::BoundaryLink& l = links[std::size_t(k)];
        const Vec f = S::link_force(l.direction, exchange_.velocity[std::size_t(k)],
                                    exchange_.f_out[std::size_t(k)], exchange_.f_back[std::size_t(k)]);
        // Integer link counts (lacking_links.hpp). A shell's inner and outer links cancel in
        // pairs; where two discs' interiors touch, each lacks the outer links there.
        mine.add(bodies_, b, l);
        bodies_.add(sum, o, f[0], f[1], l.x + 0.5 * lbm::d2q9::ex[l.direction],
                    l.y + 0.5 * lbm::d2q9::ey[l.direction]);
      }
      run_sum_[std::size_t(r)] = sum;
    }
  }
  for (const LackingLinks& part : lacking_parts_) lacking_.merge(part);
  std::fill(link_loads_.begin(), link_loads_.end(), Load{});
  for (std::ptrdiff_t r = 0; r < runs; ++r)
    add_load(link_loads_[std::size_t(run_body_[std::size_t(r)])], run_sum_[std::size_t(r)]);
}

template <class S>
void Coupler::collect_walls() {
  // The domain walls' momentum exchange in their link order, from the populations map() read
  // before the step (Fluid::wall_link_populations: what the step bounced back there).
  Vec wall{0.0, 0.0};
  const std::vector<lbm::BoundaryLink>& links = fluid_.wall_links();
  if (wall_exchange_.f_out.size() != links.size())
    throw std::logic_error("Coupler::collect: the wall links changed since map()");
  for (std::size_t k = 0; k < links.size(); ++k) {
    const Vec f = S::link_force(links[k].direction, wall_exchange_.velocity[k], wall_exchange_.f_out[k],
                                wall_exchange_.f_back[k]);
    wall[0] += f[0];
    wall[1] += f[1];
  }
  boundary_force_ = wall;
}

void Coupler::track_boundary_force(bool on) {
  track_boundary_force_ = on;
  if (on) fluid_.wall_link_populations(wall_exchange_);  // for the coming step
}

Vec Coupler::boundary_force() const {
  if (!track_boundary_force_)
    throw std::logic_error("Coupler::boundary_force: call track_boundary_force(true) before the steps");
  return boundary_force_;
}

template <class S>
void Coupler::collect() {
  // The scheme's δF per link, summed per body in link order (deterministic); eqs. (18)–(19)
  // with the torque of δF about R applied at the link midpoint x_w.
  // link_owner_ belongs to the current list: map() derives it with every list it makes, and
  // load() with the restored one (derive_link_owners).
  const std::vector<lbm::BoundaryLink>& links = fluid_.boundary_links();
  if (link_owner_.size() != links.size())
    throw std::logic_error("Coupler::collect: the link owners were not derived for the current link list");
  lacking_.reset(bodies_);  // both paths count the lacking links (lacking_links.hpp)
  if (serial_collect_)
    collect_serial<S>(links);
  else
    collect_by_owner<S>(links);
  if (track_boundary_force_) collect_walls<S>();
  if constexpr (S::needs_solid_fraction) {
    // The node forces per owning disc in node order (deterministic), torque about R at the
    // node (coupling/psm/scheme.hpp).
    const double tau = fluid_.params().tau;
    const Vec& body_force = fluid_.params().body_force;
    const auto nx = std::uint32_t(fluid_.nx());
    const std::vector<std::int32_t>& owners = solid_fraction_.owners();
    for (std::size_t k = 0; k < partial_.node.size(); ++k) {
      const double b = lbm::psm_weight(partial_.solid_fraction[k], tau, partial_.linear_weighting);
      const Vec f = S::node_force(partial_.momentum[k], b, body_force);
      const std::uint32_t n = partial_.node[k];
      bodies_.add(link_loads_[std::size_t(owners[k])], owners[k], f[0], f[1], int(n % nx), int(n / nx));
    }
  }
}

void Coupler::apply(dem::DemSystem& dem) {
  (this->*collect_)();
  auto& p = dem.particles_mutable();
  for (int b = 0; b < bodies_.size(); ++b) {
    const int i = bodies_[b].particle;
    if (i < 0) continue;  // a wall: the fluid does not move it
    const auto k = std::size_t(i);
    const Load& a = link_loads_[std::size_t(b)];
    const Load& c = impulse_loads_[std::size_t(b)];
    const Load& d = background_loads_[k];
    Load now{a.fx + c.fx + d.fx, a.fy + c.fy + d.fy, a.torque + c.torque};
    // The rest pressure on the links the disc lacks where it touches another solid
    // (lacking_links.hpp): +0.0 unless it touches one, so that the sum above stays bit for bit.
    const Load e = lacking_.load(bodies_, b, lacking_model_);
    if (e.fx != 0.0 || e.fy != 0.0 || e.torque != 0.0)
      now = {now.fx + e.fx, now.fy + e.fy, now.torque + e.torque};
    if (params_.force_averaging == 2) {
      // Mean of this step's and the last step's load (the first step has no last one). Over a
      // run the body receives the same impulse, half a step later.
      const Load last = have_last_ ? last_loads_[k] : now;
      last_loads_[k] = now;
      now = {0.5 * (now.fx + last.fx), 0.5 * (now.fy + last.fy), 0.5 * (now.torque + last.torque)};
    }
    p.external_fx[k] = units_.force_to_si(now.fx);
    p.external_fy[k] = units_.force_to_si(now.fy);
    p.external_torque[k] = units_.torque_to_si(now.torque);
  }
  have_last_ = true;
}

namespace {
void write_loads(dem::DemSystem& dem, const std::vector<Load>& loads, const Units& units) {
  auto& p = dem.particles_mutable();
  for (std::size_t k = 0; k < loads.size(); ++k) {
    p.external_fx[k] = units.force_to_si(loads[k].fx);
    p.external_fy[k] = units.force_to_si(loads[k].fy);
    p.external_torque[k] = units.torque_to_si(loads[k].torque);
  }
}
}  // namespace

void Coupler::apply_buoyancy(dem::DemSystem& dem) const {
  write_loads(dem, buoyancy_loads_, units_);
}
void Coupler::apply_background(dem::DemSystem& dem) const {
  write_loads(dem, background_loads_, units_);
}

}  // namespace lbdem::coupling
