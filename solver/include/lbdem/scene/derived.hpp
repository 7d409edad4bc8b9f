#pragma once
// Derived parameters of a scene (what `lbdem check` prints) and the stability rules that
// reject a scene before it runs (SPEC.md §2, §6).
#include <optional>
#include <string>
#include <vector>

#include "lbdem/lattice/params.hpp"
#include "lbdem/scene/overlaps.hpp"
#include "lbdem/scene/scene.hpp"
#include "lbdem/units/units.hpp"

namespace lbdem {

struct DerivedParameters {
  // fluid (present when the scene has a fluid)
  std::optional<Units> units;
  /// What the fluid is built from (lattice units): the only SI → lattice conversion of the fluid.
  std::optional<lbm::FluidParams> fluid;
  double tau = 0.0;                    // relaxation time (BGK; TRT: τ⁺)
  double nu_lattice = 0.0;             // lattice viscosity (τ − ½)/3
  int nx = 0, ny = 0;                  // lattice size
  double expected_max_velocity = 0.0;  // [m/s]
  bool unbounded_forcing = false;      // a body force with no wall across it (check_stability)
  double settling_velocity = 0.0;      // largest terminal velocity estimate of the discs [m/s]
  double mach = 0.0;                   // u_max / c_s
  double reynolds = 0.0;               // u_max · L / ν with L the grain diameter (or channel width)
  double grain_diameter_cells = 0.0;   // largest grain, in lattice units
  // solids
  std::size_t particle_count = 0;
  double dem_critical_dt = 0.0;    // min over particles of √(m/kn) [s] (paper §4.2)
  double contact_duration = 0.0;   // π √(m*/kn) [s] for two equal smallest discs
  double dem_dt = 0.0;             // [s]
  int dem_substeps = 1;            // DEM sub-steps per LBM step
  double substeps_needed = 0;      // > 0 (or NaN): the sub-steps derived exceeded the bound (refused)
  std::string coupling_map_refusal;  // non-empty: outside the coupling's stability map (refused)
  double steps_per_contact = 0.0;  // contact_duration / dem_dt
  double inertial_number = 0.0;    // I = γ̇ d / √(p/ρs) of the fastest loading stage (0 if none)
  OverlapEstimate overlap;         // the largest overlap expected (scene/overlaps.hpp)
  double overlap_bound = 0.0;      // the ratio the run stops at (given, or from `overlap`)
  double memory_bytes = 0.0;       // estimate
  std::vector<std::string> notes;  // human-readable remarks
};

/// The fluid section (SI) in lattice units: τ (already derived by derive()), the body force
/// F = a_f (ρ0 = 1), boundary velocities and Zou–He densities (eq. 8), the initial velocity.
lbm::FluidParams fluid_params(const FluidScene& fluid, const Units& units, double tau, int nx, int ny);

/// Computes the derived parameters. Throws SceneError for inconsistent input.
DerivedParameters derive(const Scene& scene);

/// Applies the stability rules (τ margin, Mach, DEM step, overlaps, geometry, measured LBM
/// stability map). Throws SceneError naming the JSON path and the rule.
void check_stability(const Scene& scene, const DerivedParameters& d);

/// The table `lbdem check` prints.
std::string format_derived(const Scene& scene, const DerivedParameters& d);

}  // namespace lbdem
