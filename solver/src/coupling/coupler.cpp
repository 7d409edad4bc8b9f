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
  choose_scheme();
  if (partially_saturated_) {
    mapping_.set_solid_discs(false);
    partial_.linear_weighting = params.psm_weighting == PsmWeighting::Linear;
    fluid_.set_partial_saturation(&partial_);
  }
  if (interior_fluid_) mapping_.set_interior_discs(true);
  set_bodies(bodies, dem);
  // The link exchange (coupler_links.cpp): fused into the fluid step's row pass, or the batch
  // form with its per-link arrays (map() writes u_w, the step both populations, apply() sums).
  exchange_.reference_density = params.wall_density == WallDensity::Reference;
  set_fused(!interior_fluid_ && !partially_saturated_);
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
  lacking_counted_ = lacking_kept_ = false;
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
  map_links();
  // The walls' populations as the coming step will bounce them back (after the refills).
  if (track_boundary_force_) fluid_.wall_link_populations(wall_exchange_);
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
