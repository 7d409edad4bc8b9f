#pragma once
// lbdem::Simulation — one scene's time loop. It owns only what the scene needs: a fluid lattice
// if the scene has "fluid", a DEM system if it has "solids" (with the bond pass only when the
// scene has "bonds"), and the loading programme (sim/loading_programme.hpp).
//
// One step reads top to bottom (paper Fig. 1, SPEC.md §1.4); the coupled phases run only when
// the scene has both a fluid and solids, a frozen-fluid stage skips the mapping and the fluid, and
// a held-solids stage skips the DEM:
//   mapping        bodies at t → solid nodes, link velocities, Aidun impulses (eqs. 20–23)
//   fluid          one LBM step; its batch link exchange applies eq. (16) on the solid links
//                  and sums the momentum exchange per body (eqs. 17–19)
//   hydrodynamics  force and torque → external DEM forces (buoyancy only while frozen)
//   dem            the DEM sub-steps to t + δt with the hydrodynamic force held fixed
//   loading        stage end conditions, bond installation, wall motions of the next stage
//   monitors       the fluid health check and the steady-state measure
// Each phase has its own timer (Timers) so that the summary breaks the cost down; the output
// writes are timed by `lbdem run` (sim/run.cpp), which does them.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lbdem/coupling/coupler.hpp"
#include "lbdem/dem/dem_system.hpp"
#include "lbdem/diagnostics/force_coefficients.hpp"
#include "lbdem/diagnostics/produced_grains.hpp"
#include "lbdem/lattice/fluid.hpp"
#include "lbdem/scene/derived.hpp"
#include "lbdem/scene/scene.hpp"
#include "lbdem/sim/loading_programme.hpp"

namespace lbdem {

/// Accumulated wall time per phase of Simulation::step() [s].
struct Timers {
  double fluid = 0, mapping = 0, hydrodynamics = 0, dem = 0, loading = 0, monitors = 0;
};

/// One row of the monitor time series (SI). Fields that a scene does not have stay NaN.
struct MonitorRow {
  std::vector<std::string> names;
  std::vector<double> values;
  /// The fluid pass of the row found a node that is not finite, has ρ ≤ 0, or moves above the
  /// runtime bound (twice the scene's Mach limit): Fluid::check_health must name it.
  bool fluid_flagged = false;
};

class Simulation {
 public:
  explicit Simulation(const Scene& scene);

  /// Advances one step: one LBM step (with its DEM sub-steps) in a fluid scene, one DEM step in
  /// a DEM-only scene. Throws NumericalError when the state leaves its validity domain.
  void step();
  /// True when a stop condition of the scene holds.
  bool finished() const;

  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  double dt() const { return dt_; }
  const Timers& timers() const { return timers_; }
  /// Σ over the fluid steps this process ran of the fluid nodes updated (frozen steps run none):
  /// with timers().fluid, the fluid's MLUPS. Not state: a restart counts from 0, as the timers.
  double fluid_node_updates() const { return fluid_node_updates_; }
  const DerivedParameters& derived() const { return derived_; }
  const Scene& scene() const { return scene_; }

  bool has_fluid() const { return fluid_ != nullptr; }
  bool has_dem() const { return dem_ != nullptr; }
  /// Mutable access: the caller may change the fluid, so the ledger's known mass is dropped.
  lbm::Fluid* fluid() {
    fluid_changed();
    return fluid_.get();
  }
  const lbm::Fluid* fluid() const { return fluid_.get(); }
  dem::DemSystem* dem() { return dem_.get(); }
  const dem::DemSystem* dem() const { return dem_.get(); }
  bool coupled() const { return coupler_ != nullptr; }
  /// The fluid mass ledger of each coupled step in the monitors (fluid_mass_mapped_lattice,
  /// fluid_mass_stepped_lattice; issue 10 verification 6): `lbdem run` keeps it when the rows
  /// are written every step, since its figures are per step.
  void keep_mass_ledger(bool on) { mass_ledger_ = on && coupler_ != nullptr; }
  /// The ledger of the last step (with keep_mass_ledger): the mass Σρ its fluid step changed
  /// (lattice units; what the mapping moved is the monitors' fluid_mass_mapped_lattice).
  double stepped_mass() const { return stepped_mass_; }
  const coupling::Coupler* coupler() const { return coupler_.get(); }
  coupling::Coupler* coupler() { return coupler_.get(); }

  /// Current loading stage index (size() of the programme when it has ended).
  std::size_t stage() const { return loading_->stage(); }
  std::string stage_name() const { return loading_->stage_name(); }
  /// Axial strain ε_yy = (H_ref − H)/H_ref between the y-normal walls, H_ref at the start of
  /// the first stage that drives a y-normal wall by velocity (0 before). Volumetric likewise.
  double axial_strain() const { return loading_->axial_strain(); }
  double volumetric_strain() const { return loading_->volumetric_strain(); }
  /// Mean compressive stress of the walls whose normal is along x (σxx) or y (σyy) [Pa].
  double wall_stress_xx() const { return loading_->wall_stress_xx(); }
  double wall_stress_yy() const { return loading_->wall_stress_yy(); }

  MonitorRow monitor_row() const;
  /// The runtime Mach bound: twice the scene's fluid.mach_limit (the scene was admitted with its
  /// expected Mach below the limit; a flow that doubles it has left the validity domain).
  double mach_bound() const { return 2.0 * scene_.fluid->mach_limit; }
  /// The row just built was written: what the rows gather between them starts anew
  /// (fluid_max_mach_steps).
  void row_written() { steps_health_ = {}; }
  /// Expected total steps when the stop is by time or steps (for the ETA), else 0.
  std::int64_t expected_steps() const;

  /// Checkpoint (io/checkpoint.hpp; sim/simulation_checkpoint.cpp): time, step count, the
  /// steady-state measure and each part's own state (fluid, DEM, coupler, loading programme).
  /// load() needs a Simulation built from the same scene; it replaces the whole state.
  void save(ArchiveWriter& w) const;
  void load(ArchiveReader& r);

 private:
  void mapping_phase();
  void fluid_phase();
  void hydrodynamics_phase(bool frozen);
  void dem_phase();
  void loading_phase();
  void health_phase();
  void after_excavation();                 // the coupler and produced grains follow the DEM
  coupling::BodySetup body_setup() const;  // the coupler's view of the DEM's current discs
  /// The parts this scene has, as bits (fluid 1, DEM 2, coupler 4): a checkpoint's must match.
  std::uint8_t parts() const { return std::uint8_t((fluid_ ? 1 : 0) | (dem_ ? 2 : 0) | (coupler_ ? 4 : 0)); }

  Scene scene_;
  DerivedParameters derived_;
  std::unique_ptr<lbm::Fluid> fluid_;
  std::unique_ptr<dem::DemSystem> dem_;
  std::unique_ptr<coupling::Coupler> coupler_;  // after fluid_ and dem_: destroyed first
  double dt_ = 0;                               // [s] one Simulation step
  double time_ = 0;
  std::int64_t steps_ = 0;
  Timers timers_;
  double fluid_node_updates_ = 0;

  std::optional<LoadingProgramme> loading_;              // built last: stage 0 sets wall motions
  std::optional<ForceCoefficients> coefficients_;        // output.force_coefficients
  std::optional<diagnostics::ProducedGrains> produced_;  // scenes with a cavity
  bool static_criteria_ = false;                         // a stage ends on the PFC criteria
  std::size_t tracked_ = 0;                              // discs with monitor columns

  // fluid steady-state stop
  double last_max_speed_ = -1;
  double last_relative_change_ = INFINITY;
  int fluid_check_interval_ = 50;

  // The fluid mass ledger (issue 10 verification 6), lattice units, of the current step: the
  // mass Σρ its mapping events moved (covered nodes' mass out, refilled nodes' mass in, an
  // excavation's released nodes in) and the mass its fluid step changed (the moving-wall term
  // of eq. (16) injects 2 w_α ρ e_α·u_w / c_s² per link; streaming, the collision and the
  // resting walls conserve it). Off unless asked (keep_mass_ledger). Each sum costs about the
  // reads of a fluid step, so one phase's "after" is the next one's "before": ledger_mass()
  // sums only when known_mass_ (the mass of the fluid as it is now) is unset, and every change
  // of the fluid outside the ledger's phases unsets it (load(), the non-const fluid()).
  double ledger_mass();
  bool mass_ledger_ = false;
  double mapped_mass_ = 0, stepped_mass_ = 0;
  std::optional<double> known_mass_;
  // The fluid pass of the last monitor row (Fluid::moments), kept while the fluid is unchanged:
  // the rows of frozen stages read it once.
  mutable std::optional<lbm::Fluid::Moments> row_moments_;
  // The kernels' health reductions (lattice/step_health.hpp) merged over the fluid steps since the
  // last written row: fluid_max_mach_steps holds the peaks that fall between sparse rows.
  lbm::StepHealth steps_health_;
  /// Something changed the fluid's populations or geometry: the known figures are stale.
  void fluid_changed() {
    known_mass_.reset();
    row_moments_.reset();
  }
};

}  // namespace lbdem
