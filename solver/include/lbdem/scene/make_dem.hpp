#pragma once
// The scene → DEM step: a DemSystem built from the scene's SI structs. The Simulation and the
// verification tests share this one path.
#include <cstdint>
#include <optional>

#include "lbdem/dem/dem_system.hpp"
#include "lbdem/scene/scene.hpp"

namespace lbdem::dem {

/// The switches a scene file does not (yet) expose.
struct DemOptions {
  bool clip_normal_tension = false;
  bool brute_force_neighbours = false;
  std::int64_t parallel_min_particles = 4096;  // DemConfig::parallel_min_particles
  /// Ladd's shell (coupling/ladd_shell/scheme.hpp): the fluid density ρf whose interior fluid
  /// the discs keep; each disc then integrates with m − ρf π r_h² t and I − ½ ρf π r_h⁴ t
  /// (r_h = hydraulic_radius_ratio · r). 0: the solid's own mass and inertia.
  double interior_fluid_density = 0.0;
};

/// A disc's mass in the DEM: ρs π r² t, less the interior fluid ρf π r_h² t of Ladd's shell
/// (DemOptions::interior_fluid_density; 0 for the other schemes). make_dem and the scene
/// check's critical step both use it.
double dem_disc_mass(const Material& material, double radius, double thickness, double interior_fluid_density);
/// ρf for a scene coupled with a scheme that keeps the discs' interior fluid, else 0.
double interior_fluid_density(const Scene& scene);

/// Builds a DemSystem from the scene structs (SI), with the bond parameters of `bonds` (the
/// scene's "bonds" section; none = no bonds can be installed). Particles must already be
/// expanded from generators into `solids.particles`. The values are validated by the loader and
/// derive() (see make_dem.cpp); a material name missing from `solids.materials` throws
/// std::invalid_argument.
DemSystem make_dem(const SolidsScene& solids, const Domain& domain,
                   const std::optional<BondScene>& bonds = std::nullopt, const DemOptions& options = {});

}  // namespace lbdem::dem
