#pragma once
// The loading programme of a scene (scenes/README.md, `loading`; SPEC.md §1.2–1.3): stages run
// in order; each sets its wall motions when it begins and ends when its end condition holds
// (duration, axial strain, the equilibrium condition — servo walls within tolerance of their
// targets and the PFC static criteria, kinetic/elastic energy and mean unbalanced / mean contact
// force, each given one holding for a settle time — or a settled mass flux); the contact bonds
// are installed at the end of the stage the scene names; a held stage stops every disc and wall
// and the DEM does not step in it; a stage with `excavate` deletes the discs whose centre lies in
// its circle when it begins (before its wall motions; DemSystem::remove_particles); strains are measured
// against the wall geometry at the start of the first stage that drives a y-normal wall by velocity (after
// consolidation).
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "lbdem/dem/dem_system.hpp"
#include "lbdem/lattice/fluid.hpp"
#include "lbdem/scene/scene.hpp"

namespace lbdem {

class LoadingProgramme {
 public:
  /// Begins stage 0 (its wall motions) when the scene has stages. `dem` may be null (a scene
  /// without solids); it must outlive the programme, as must `fluid` (null without a fluid).
  /// `flux_scale` turns the lattice Σρu_x / (nx ny) into the SI mass flux [kg/(m² s)].
  LoadingProgramme(const Scene& scene, dem::DemSystem* dem, const lbm::Fluid* fluid = nullptr,
                   double flux_scale = 0.0);

  /// After a step that reached `time`: ends the stage when its end condition holds (installing
  /// bonds after it if the scene says so, then beginning the next stage). Throws NumericalError
  /// when the stage has run past its max_duration.
  void advance(double time, std::int64_t step, double dt);

  /// Current stage index (the number of stages once the programme has ended).
  std::size_t stage() const { return stage_; }
  std::string stage_name() const;
  bool over() const { return over_; }
  /// True during a stage with "fluid": "frozen".
  bool fluid_frozen() const;
  /// True during a stage with "solids": "held" (the DEM does not step).
  bool solids_held() const;
  /// The superficial mass flux Σρu_x / (nx ny) of the fluid [kg/(m² s)] (0 without a fluid).
  double mass_flux_x() const;
  /// True once after a frozen stage ends: the coupler then re-maps without Aidun impulses.
  bool take_remap();
  /// Once after a stage began with an excavation: the flags (one per disc before it) of the
  /// discs it deleted, for the parts that keep a per-disc list (coupler, produced grains).
  std::optional<std::vector<std::uint8_t>> take_excavation();

  /// ε_yy = (H_ref − H)/H_ref between the y-normal walls (0 before the reference is taken);
  /// volumetric strain (A_ref − A)/A_ref of the wall box likewise.
  double axial_strain() const;
  double volumetric_strain() const;
  /// Mean compressive stress of the walls whose normal is along x (σxx) or y (σyy) [Pa].
  double wall_stress_xx() const { return mean_wall_stress(x_walls_); }
  double wall_stress_yy() const { return mean_wall_stress(y_walls_); }
  /// True when some wall is normal to x or y (the strain and stress monitors exist).
  bool has_axis_walls() const { return !x_walls_.empty() || !y_walls_.empty(); }

  /// Checkpoint (io/checkpoint.hpp; sim/loading_checkpoint.cpp): stage, its start, the settle
  /// clock, the reference geometry, the remap flag. The wall motions and the stage's damping
  /// are the DEM's state and travel with it.
  void save(ArchiveWriter& w) const;
  void load(ArchiveReader& r);

 private:
  void begin(std::size_t k, double time);
  void end(double time);
  bool end_condition_holds(double time, double dt);
  bool equilibrium_holds() const;
  bool flux_sampled(double time, double dt) const;
  bool flux_settled(double time);
  void take_reference_geometry();
  std::optional<double> wall_span(const std::vector<int>& walls, int axis) const;
  double mean_wall_stress(const std::vector<int>& walls) const;

  std::vector<LoadingStage> stages_;
  std::optional<BondScene> bonds_;
  dem::DemSystem* dem_;
  const lbm::Fluid* fluid_;
  double flux_scale_;
  std::deque<std::pair<double, double>> flux_window_;  // (time, flux) over the stage's window
  std::size_t stage_ = 0;
  double stage_start_ = 0;
  double settled_since_ = -1;
  bool over_ = false;
  bool remap_ = false;
  std::optional<std::vector<std::uint8_t>> excavated_;  // taken by the Simulation in the same step
  std::optional<double> reference_height_, reference_width_;
  std::vector<int> x_walls_, y_walls_;  // walls by normal direction
};

}  // namespace lbdem
