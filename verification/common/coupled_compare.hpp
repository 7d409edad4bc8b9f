#pragma once
// Two coupled simulations of one scene, one on the incremental map and one on the plain
// reference path (Coupler::use_reference_mapping), compared after a step: the same cover and
// uncover counts, the same per-body link and impulse loads (the per-body collect against the
// serial one) and domain-wall force, the same boundary-link list, the
// same solid nodes and populations, all bit for bit. Non-const: the fluid derives its link list
// on demand.
#include "lbdem/sim/simulation.hpp"

namespace lbdem::verify {

bool same_coupled_state(Simulation& fast, Simulation& plain);

}  // namespace lbdem::verify
