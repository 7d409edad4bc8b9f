#pragma once
// Contact overlaps in `lbdem check` (issue 12, what fails 4): the scene's initial disc–disc and
// disc–wall overlaps are refused beyond the allowed fraction of the radius, and the largest
// overlap the run is expected to reach is estimated, so that
// `lbdem check` and `lbdem run` agree: the run stops with exit 3 when an overlap exceeds
// max_overlap_ratio × the smaller radius (DemConfig), and a physically fine scene with soft
// contacts (Table 1's kn = 2.5e4 N/m under gravity) overlaps by more than the old fixed 0.2 r.
//
// Per disc i (mass m, radius r, the softest normal stiffness k of its contacts: its own kn for
// a disc–disc contact, kn in series with a wall's, dem/species_mixing.hpp):
//   impact   δ_d = v √(m/k)  — an undamped linear spring (eq. 9 with Cn = 0) stopping a mass m
//            (a disc meeting a pile or a wall: the partner's mass is taken as infinite, so
//            m* = m, an upper estimate for two equal discs, whose m* is m/2) from the approach
//            speed v, ½ m v² = ½ k δ²;
//            v² = v0² + v_f², v0 the disc's own speed |v| + |ω| r plus the fastest other disc's
//            or wall's speed, v_f the fall speed √(2 g H) over the drop H of the highest disc's
//            lowest point to the support (a floor wall below the discs, else the lowest disc's
//            lowest point), capped by the terminal settling speed in a coupled scene;
//   weight   δ_w = N m g / k  — the weight of the N = 1 + ⌊H / (√3 r)⌋ hexagonal layers (at
//            most the number of discs) on one contact (an upper estimate: a hexagonal column
//            splits it over two contacts at ±30°);
//   servo    δ_s = σ 2r t / k — a servo wall's stress σ over one grain's section 2r t;
// and the estimate is the compression of a linear spring under the constant load
// k (δ_w + δ_s) hit at v, δ = δ_w + δ_s + √((δ_w + δ_s)² + δ_d²), over r, the largest over the
// discs (exact for one undamped disc dropped on a floor: verification/dem_impact).
#include <string>

#include "lbdem/scene/scene.hpp"

namespace lbdem {

struct OverlapEstimate {
  double ratio = 0.0;            // expected largest overlap / radius
  double impact_velocity = 0.0;  // v of the disc that gives `ratio` [m/s]
  double impact_ratio = 0.0;     // its δ_d / r
  double weight_ratio = 0.0;     // δ_w / r
  double servo_ratio = 0.0;      // δ_s / r
  std::string material;          // that disc's material (the kn a message points at)
};

/// The bound `run` stops at when the scene does not give max_overlap_ratio: at least the
/// historical 0.2, else this factor over the estimate, below kMaxOverlapRatioCap. The estimate
/// is exact for one disc and above what a packing reaches (the column collapse of
/// verification/dem_impact reaches 0.47 of it), but two impacts arriving on one contact at
/// once add, which the margin covers.
inline constexpr double kDefaultOverlapRatio = 0.2;
inline constexpr double kOverlapMargin = 1.25;
/// Beyond 0.9 r two discs are nearly through each other: the linear contact of eq. (9) means
/// nothing there, and check refuses a scene whose estimate reaches it (stiffen kn).
inline constexpr double kMaxOverlapRatioCap = 0.9;

/// `settling_velocity` caps the fall speed in coupled scenes (DerivedParameters; 0 = no fluid).
OverlapEstimate estimate_overlap(const SolidsScene& solids, const Domain& domain, double settling_velocity);

/// The overlap bound of the run: the scene's max_overlap_ratio when given, else
/// max(kDefaultOverlapRatio, kOverlapMargin × estimate) capped at kMaxOverlapRatioCap.
double overlap_bound(const SolidsScene& solids, const OverlapEstimate& estimate);

/// Throws SceneError (exit 2) for an initial disc–disc or disc–wall overlap above the scene's
/// max_overlap_ratio (or kDefaultOverlapRatio) × the smaller radius, naming the particle, and
/// for an expected overlap of kMaxOverlapRatioCap or more with no max_overlap_ratio given,
/// naming the material's kn. An estimate above a given max_overlap_ratio is a note (derive()).
void check_overlaps(const SolidsScene& solids, const OverlapEstimate& estimate);

}  // namespace lbdem
