#pragma once
// The coupling's measured stability map (issue 9 Verification 7): per scheme and force
// averaging, whether a settling disc ran stably over a grid of density ratios ρs/ρf and τ
// (verification/coupling_stability: the shipped settling scene at d = 10 δx, falling at Faxén's
// Stokes bound of 0.01 δx/δt and landing on the bottom wall, 20 000 LBM steps). Compiled in from
// reference-data/coupling_stability/map_<scheme>.csv (a test keeps the two equal). `lbdem check`
// refuses a coupled scene whose disc density ratio and τ lie in a cell of the map where every
// measured corner was unstable (for discs resolved no finer than the map's), and notes the
// other cells with unstable corners (scene/derived.cpp).
#include <span>

#include "lbdem/coupling/params.hpp"

namespace lbdem::coupling {

/// The map's disc resolution, cells per diameter (reference-data/coupling_stability/meta.json
/// cells_per_diameter; a test keeps them equal): check refuses by the map only scenes whose discs
/// are resolved no finer.
inline constexpr double kMapCellsPerDiameter = 10.0;

struct CouplingStabilityPoint {
  Scheme scheme;
  int force_averaging;
  double density_ratio;
  double tau;
  bool stable;
};

/// The compiled table (by scheme, force averaging, density ratio, τ).
std::span<const CouplingStabilityPoint> coupling_stability_map();

/// Where (ρs/ρf, τ) falls in the map of one scheme and force averaging: the cell of measured
/// points around it (one point when it is a measured one, two on a grid line) and how many of
/// them were unstable. `measured` is false outside the map's range (or for a scheme or force
/// averaging the map does not hold): the map then says nothing.
struct CouplingMapCell {
  bool measured = false;
  int corners = 0, unstable = 0;
  double ratio_low = 0, ratio_high = 0, tau_low = 0, tau_high = 0;
};
CouplingMapCell coupling_map_cell(Scheme scheme, int force_averaging, double density_ratio, double tau);

}  // namespace lbdem::coupling
