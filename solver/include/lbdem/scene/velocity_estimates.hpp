#pragma once
// The velocities `lbdem check` expects a scene to reach (scene/derived.cpp): the flow's own
// (forcing against its walls) and the settling of its discs, for the Mach check and the
// overlap estimate (scene/overlaps.hpp).
#include <string>
#include <vector>

#include "lbdem/scene/scene.hpp"

namespace lbdem {

/// Largest speed the fluid is expected to reach [m/s] (velocity_estimates.cpp); notes appended.
/// `unbounded` is set for a body force with no wall across it.
double estimate_max_velocity(const Scene& sc, std::vector<std::string>& notes, bool& unbounded);
/// Terminal settling velocity of the scene's discs [m/s] (0 without coupled discs); notes appended.
double estimate_settling_velocity(const Scene& sc, std::vector<std::string>& notes);

}  // namespace lbdem
