#pragma once
// The measured stability map of the D2Q9 fluid: the largest lid Mach number Ma = U/c_s that a
// lid-driven cavity survives, against τ, for BGK, TRT (Λ = 3/16) and MRT (its default rates,
// lattice/params.hpp; a scene with other rates is not covered by the map). Measured by
// verification/lbm_stability (bisection, criterion in reference-data/lbm_stability/meta.json)
// and compiled in from reference-data/lbm_stability/stability_map.csv (a test keeps the two
// equal). `lbdem check` refuses scenes whose expected Mach lies above the map.
#include <span>

#include "lbdem/lattice/params.hpp"

namespace lbdem::lbm {

struct StabilityPoint {
  double tau;
  double max_mach_bgk;
  double max_mach_trt;
  double max_mach_mrt;  // MRT with the default s_e, s_ε (FluidParams)
};

/// The compiled table, ordered by τ.
std::span<const StabilityPoint> stability_map();

/// Largest stable Mach number at τ, linearly interpolated between measured points. Returns
/// NaN when τ lies outside the measured range [first τ, last τ] (no extrapolation: the caller
/// should then say that the scene is outside the measured stability map). MRT: the map of
/// the default rates (the caller decides whether a scene's rates are those).
double max_stable_mach(CollisionOperator op, double tau);

}  // namespace lbdem::lbm
