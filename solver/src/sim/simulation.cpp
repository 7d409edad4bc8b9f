#include "lbdem/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lbdem/core/error.hpp"
#include "lbdem/lattice/d2q9.hpp"
#include "lbdem/scene/make_dem.hpp"
#include "lbdem/scene/periodicity.hpp"

namespace lbdem {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
/// Up to this many particles, the monitors carry every particle's state.
constexpr std::size_t kTrackedParticles = 8;

/// Runs `fn` and adds its wall time to `acc`.
template <class Fn>
void timed(double& acc, Fn&& fn) {
  auto t0 = Clock::now();
  fn();
  acc += seconds_since(t0);
}

}  // namespace

Simulation::Simulation(const Scene& scene) : scene_(scene), derived_(derive(scene)) {
  check_stability(scene_, derived_);
  if (scene_.fluid) {
    fluid_ = std::make_unique<lbm::Fluid>(*derived_.fluid);
    dt_ = derived_.units->dt();
    // A full health pass costs about one step: every 50 steps (and the steady-state measure
    // with it). Every step the kernels' own reduction is tested (health_phase).
    fluid_check_interval_ = 50;
  }
  if (scene_.solids) {
    Domain domain = scene_.domain;  // with the DEM's periodic axes of the rule filled in
    const std::array<bool, 2> periodic = dem_periodicity(scene_);
    domain.periodic_x = periodic[0];
    domain.periodic_y = periodic[1];
    // The overlap bound the run stops at: the scene's, or resolved from check's estimate
    // (scene/overlaps.hpp); the resolved scene written to the output folder shows it.
    scene_.solids->max_overlap_ratio = derived_.overlap_bound;
    dem::DemOptions options;
    options.interior_fluid_density = dem::interior_fluid_density(scene_);  // Ladd's shell: m − ρf V
    dem_ = std::make_unique<dem::DemSystem>(dem::make_dem(*scene_.solids, domain, scene_.bonds, options));
    dem_->set_dt(derived_.dem_dt);
    if (!fluid_) dt_ = derived_.dem_dt;
    if (scene_.bonds && scene_.bonds->install == BondScene::Install::AtStart) dem_->install_bonds();
  }
  if (fluid_ && dem_) {
    // What the coupler needs of the bodies and of the background pressure, from the scene.
    const auto& solids = *scene_.solids;
    const coupling::BodySetup bodies = body_setup();
    const coupling::BackgroundPressure background{scene_.fluid->density, scene_.domain.thickness,
                                                  fluid_acceleration(*scene_.fluid), solids.gravity};
    coupler_ = std::make_unique<coupling::Coupler>(scene_.coupling.value_or(coupling::CouplingParams{}),
                                                   bodies, background, *derived_.units, *fluid_, *dem_);
    coupler_->initialise(*dem_);
    // The DEM's first half kick uses the forces of this evaluation: give it the static part of
    // the fluid force (buoyancy, background pressure) rather than gravity alone.
    if (!scene_.loading.empty() && scene_.loading[0].frozen_fluid)
      coupler_->apply_buoyancy(*dem_);
    else
      coupler_->apply_background(*dem_);
    dem_->refresh();
    const auto& out = scene_.output;
    if (out.force_reference_velocity > 0)
      coefficients_.emplace(scene_.fluid->density, out.force_reference_velocity, out.force_reference_length,
                            scene_.domain.thickness, out.force_window,
                            std::min(dem_->size(), kTrackedParticles));
  }
  const double flux_scale = fluid_ ? derived_.units->density_scale() * derived_.units->velocity_scale() : 0.0;
  if (dem_ && dem_->size() <= kTrackedParticles) tracked_ = dem_->size();
  loading_.emplace(scene_, dem_.get(), fluid_.get(), flux_scale);
  produced_ = diagnostics::ProducedGrains::of(scene_);
  after_excavation();  // stage 0 may excavate
  if (produced_) produced_->update(*dem_, loading_->stage());
  for (const auto& st : scene_.loading) static_criteria_ |= st.kinetic_ratio || st.unbalanced_ratio;
}

void Simulation::step() {
  // Coupled (paper Fig. 1): map the bodies at time t, one LBM step (its link exchange sums the
  // momentum exchange), hand force and torque to the DEM, DEM sub-steps to t + δt.
  const bool frozen = loading_->fluid_frozen();
  mapped_mass_ = stepped_mass_ = 0;
  if (coupler_ && !frozen) timed(timers_.mapping, [&] { mapping_phase(); });
  if (!frozen) timed(timers_.fluid, [&] { fluid_phase(); });
  if (coupler_) timed(timers_.hydrodynamics, [&] { hydrodynamics_phase(frozen); });
  if (coefficients_ && !frozen) {
    const auto& p = dem_->particles();
    coefficients_->record(double(steps_ + 1) * dt_, p.external_fx.data(), p.external_fy.data());
  }
  if (!loading_->solids_held()) timed(timers_.dem, [&] { dem_phase(); });  // held: the DEM rests
  ++steps_;
  time_ = double(steps_) * dt_;
  timed(timers_.loading, [&] { loading_phase(); });
  timed(timers_.monitors, [&] {
    health_phase();
    if (produced_) produced_->update(*dem_, loading_->stage());
  });
}

void Simulation::mapping_phase() {
  // The first coupled step after a frozen stage re-maps the bodies without impulses (the fluid
  // did not see them move); the very first step uses the constructor's map.
  const double before = mass_ledger_ ? ledger_mass() : 0.0;
  bool wrote = true;
  if (loading_->take_remap())
    coupler_->initialise(*dem_);
  else if (steps_ > 0) {
    coupler_->map(*dem_, steps_);
    wrote = coupler_->changed_last_map() != 0;  // a map that changed no owner wrote no population
  }
  if (wrote) fluid_changed();
  if (mass_ledger_) mapped_mass_ += ledger_mass() - before;
}

// The fluid's mass now: the last phase's figure while nothing has changed the fluid since.
double Simulation::ledger_mass() {
  if (!known_mass_) known_mass_ = fluid_->total_mass();
  return *known_mass_;
}

void Simulation::hydrodynamics_phase(bool frozen) {
  if (frozen)
    coupler_->apply_buoyancy(*dem_);
  else
    coupler_->apply(*dem_);
}

void Simulation::fluid_phase() {
  if (!fluid_) return;
  const double before = mass_ledger_ ? ledger_mass() : 0.0;
  fluid_->step();
  fluid_changed();
  steps_health_.merge(fluid_->step_health());
  if (mass_ledger_) stepped_mass_ = ledger_mass() - before;
  fluid_node_updates_ += double(fluid_->fluid_node_count());  // the geometry of this step
}

void Simulation::dem_phase() {
  if (!dem_) return;
  // DEM sub-steps per LBM step (SPEC.md §1.4); one DEM step per Simulation step without fluid.
  // run(n) is bitwise equal to n × step() and saves a sweep and a barrier per step.
  dem_->run(fluid_ ? derived_.dem_substeps : 1);
}

void Simulation::health_phase() {
  if (!fluid_ || loading_->fluid_frozen()) return;
  // Runtime bound (mach_bound). Every step: the
  // max |u|², min ρ and finiteness the kernels reduced while colliding (lattice/step_health.hpp),
  // and the full pass that names the node only when they flag the step (SPEC.md §6: a blow-up
  // stops the run at the step it leaves the bounds). Every fluid_check_interval_ steps the
  // full pass runs regardless, with the steady-state measure.
  const double bound = mach_bound();
  if (steps_ % fluid_check_interval_ != 0) {
    fluid_->check_step_health(steps_, bound);
  } else {
    fluid_->check_health(steps_, bound);
    if (scene_.stop.steady_velocity_tolerance) {
      const double u = fluid_->max_speed();
      if (last_max_speed_ > 0)
        last_relative_change_ = std::abs(u - last_max_speed_) / (u * fluid_check_interval_);
      last_max_speed_ = u;
    }
  }
}

void Simulation::loading_phase() {
  loading_->advance(time_, steps_, dt_);
  after_excavation();
}

coupling::BodySetup Simulation::body_setup() const {
  const auto& particles = dem_->particles();
  coupling::BodySetup bodies;
  for (std::size_t i = 0; i < dem_->size(); ++i) {
    const std::string& species = dem_->species_names()[std::size_t(particles.species[i])];
    bodies.hydraulic_radius.push_back(scene_.solids->materials.at(species).hydraulic_radius_ratio *
                                      particles.radius[i]);
  }
  for (const auto& w : scene_.solids->walls) bodies.bounds_fluid.push_back(w.fluid_boundary);
  return bodies;
}

// A stage that began with an excavation deleted discs from the DEM (loading_programme.hpp): the
// parts with a per-disc list follow. The coupler frees the deleted discs' nodes (fluid at rest)
// and maps the rest afresh, without impulses; the DEM's next half kick uses the forces of the
// DEM's own refresh, with the external (hydrodynamic) forces of the survivors kept.
void Simulation::after_excavation() {
  const auto removed = loading_->take_excavation();
  if (!removed) return;
  const double before = mass_ledger_ ? ledger_mass() : 0.0;
  if (coupler_) coupler_->remove_bodies(*removed, body_setup(), *dem_);
  fluid_changed();
  if (mass_ledger_) mapped_mass_ += ledger_mass() - before;
  if (produced_) produced_->remove(*removed);
}

bool Simulation::finished() const {
  const auto& s = scene_.stop;
  if (s.steps && steps_ >= *s.steps) return true;
  if (s.time && time_ >= *s.time - 0.5 * dt_) return true;
  if (s.axial_strain && std::abs(axial_strain()) >= *s.axial_strain) return true;
  if (s.end_of_loading && loading_->over()) return true;
  if (s.steady_velocity_tolerance && last_relative_change_ < *s.steady_velocity_tolerance) return true;
  return false;
}

std::int64_t Simulation::expected_steps() const {
  std::int64_t n = 0;
  if (scene_.stop.steps) n = *scene_.stop.steps;
  if (scene_.stop.time) {
    auto t = std::int64_t(std::llround(*scene_.stop.time / dt_));
    n = n ? std::min(n, t) : t;
  }
  return n;
}

MonitorRow Simulation::monitor_row() const {
  MonitorRow r;
  auto add = [&](const std::string& name, double v) {
    r.names.push_back(name);
    r.values.push_back(v);
  };
  add("time_s", time_);
  add("step", double(steps_));
  add("stage", double(loading_->stage()));
  if (fluid_) {
    const auto& u = *derived_.units;
    if (!row_moments_) row_moments_ = fluid_->moments();  // one pass, kept while the fluid rests
    const auto& m = *row_moments_;  // the values total_mass() etc. would give
    const double mach = m.max_speed / std::sqrt(lbm::d2q9::cs2);  // Fluid::max_mach()
    r.fluid_flagged = !m.finite || !(mach <= mach_bound());
    add("fluid_mass_lattice", m.mass);
    // The step's mass ledger (simulation.hpp): the non-shell scheme's covers and uncovers move
    // mass by design (SPEC.md §1.4), so the row's mass is the last row's plus these two.
    if (mass_ledger_) {
      add("fluid_mass_mapped_lattice", mapped_mass_);
      add("fluid_mass_stepped_lattice", stepped_mass_);
    }
    const auto& j = m.momentum;
    add("fluid_momentum_x_lattice", j[0]);
    add("fluid_momentum_y_lattice", j[1]);
    // the superficial mass flux Σρu_x / (nx ny) that a spin-up stage waits to settle
    add("fluid_flux_x_kg_m2_s",
        j[0] / (double(fluid_->nx()) * double(fluid_->ny())) * u.density_scale() * u.velocity_scale());
    add("fluid_max_speed_m_s", u.velocity_to_si(m.max_speed));
    add("fluid_max_mach", mach);
    // The largest Mach number of the stored states since the last row, this one's included (the
    // kernels' per-step reduction).
    add("fluid_max_mach_steps", std::max(mach, steps_health_.max_mach()));
  }
  if (dem_) {
    auto m = dem_->monitors();
    add("kinetic_translational_J", m.translational_kinetic);
    add("kinetic_rotational_J", m.rotational_kinetic);
    add("elastic_J", m.elastic);
    add("dissipated_J", m.dissipated);
    // the PFC static measures (diagnostics/dem_monitors.hpp); the ratios where a stage uses them
    add("max_particle_speed_m_s", m.max_speed);
    add("mean_unbalanced_force_N", m.mean_unbalanced_force);
    add("mean_contact_force_N", m.mean_contact_force);
    if (static_criteria_) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      add("kinetic_over_elastic",
          m.elastic > 0 ? (m.translational_kinetic + m.rotational_kinetic) / m.elastic : nan);
      add("unbalanced_ratio",
          m.mean_contact_force > 0 ? m.mean_unbalanced_force / m.mean_contact_force : nan);
    }
    add("contacts", m.contacts);
    add("wall_contacts", m.wall_contacts);
    auto b = dem_->breaks();
    if (scene_.bonds) {
      add("bonds", m.bonds);
      add("breaks_total", double(b.total));
      add("breaks_tension", double(b.tension));
      add("breaks_shear", double(b.shear));
      // shear breaks by the branch of eq. (15): Ts = Rt, or Ts = μFn > Rt (bond/bond_law.hpp)
      add("breaks_shear_rt", double(b.shear_rt));
      add("breaks_shear_friction", double(b.shear_friction));
      // broken bonds per grain (each break counts at both grains; the VTP's broken_bonds field)
      const auto& per = dem_->breaks_per_particle();
      double sum = 0, most = 0;
      for (auto k : per) sum += k, most = std::max(most, double(k));
      add("broken_bonds_per_grain_mean", dem_->size() ? sum / double(dem_->size()) : 0.0);
      add("broken_bonds_per_grain_max", most);
    }
    if (produced_) {  // diagnostics/produced_grains.hpp: the sample region and the latch
      add("produced_grains", double(produced_->count()));
      add("produced_mass_kg", produced_->mass());
    }
    if (loading_->has_axis_walls()) {
      add("axial_strain", axial_strain());
      add("volumetric_strain", volumetric_strain());
      const double sxx = wall_stress_xx(), syy = wall_stress_yy();
      add("sigma_xx_Pa", sxx);
      add("sigma_yy_Pa", syy);
      add("q_Pa", syy - sxx);
      for (std::size_t w = 0; w < dem_->wall_count(); ++w)
        add("stress_" + dem_->wall(w).name + "_Pa", dem_->wall(w).stress);
      // The sample's average stress from its contact forces, Σ f ⊗ l / (A t), and its principal
      // stresses (diagnostics/dem_stress.hpp): equal to the wall stresses in equilibrium.
      if (const auto sc = dem_->contact_stress()) {
        add("contact_sigma_xx_Pa", sc->xx);
        add("contact_sigma_yy_Pa", sc->yy);
        add("contact_sigma_xy_Pa", sc->xy);
        add("contact_sigma_yx_Pa", sc->yx);
        add("contact_sigma_major_Pa", sc->major);
        add("contact_sigma_minor_Pa", sc->minor);
        add("contact_sigma_major_angle_rad", sc->major_angle);
      }
    }
    const auto& p = dem_->particles();
    if (coupler_) {
      double fx = 0, fy = 0;
      for (std::size_t i = 0; i < p.size(); ++i) fx += p.external_fx[i], fy += p.external_fy[i];
      add("hydro_fx_total_N", fx);
      add("hydro_fy_total_N", fy);
    }
    // Trajectories of small systems (settling, DKT, single-contact checks).
    // tracked_: the count at the start, so that an excavation keeps the columns (NaN once gone).
    const double gone = std::numeric_limits<double>::quiet_NaN();
    auto at = [&](const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : gone; };
    for (std::size_t i = 0; i < tracked_; ++i) {
      const std::string k = "p" + std::to_string(i) + "_";
      add(k + "x_m", at(p.x, i));
      add(k + "y_m", at(p.y, i));
      add(k + "vx_m_s", at(p.vx, i));
      add(k + "vy_m_s", at(p.vy, i));
      add(k + "omega_rad_s", at(p.omega, i));
      if (coupler_) {
        add(k + "hydro_fx_N", at(p.external_fx, i));
        add(k + "hydro_fy_N", at(p.external_fy, i));
        add(k + "hydro_torque_N_m", at(p.external_torque, i));
      }
      if (coefficients_) {
        const auto c = coefficients_->stats(i);
        add(k + "cd", c.cd);
        add(k + "cl", c.cl);
        add(k + "cd_mean", c.cd_mean);
        add(k + "cl_mean", c.cl_mean);
        add(k + "cd_noise", c.cd_noise);
        add(k + "cl_noise", c.cl_noise);
      }
    }
  }
  return r;
}

}  // namespace lbdem
