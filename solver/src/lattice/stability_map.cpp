// The compiled stability map. Values: reference-data/lbm_stability/stability_map.csv, measured
// by verification/lbm_stability (see its meta.json for the cavity, the criterion and the run).
#include "lbdem/lattice/stability_map.hpp"

#include <cmath>
#include <limits>

namespace lbdem::lbm {
namespace {

constexpr StabilityPoint kMap[] = {
#include "stability_map_table.inc"
};

}  // namespace

std::span<const StabilityPoint> stability_map() { return {kMap, std::size(kMap)}; }

double max_stable_mach(CollisionOperator op, double tau) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(tau)) return nan;
  const auto map = stability_map();
  if (map.empty() || tau < map.front().tau || tau > map.back().tau) return nan;
  auto value = [&](const StabilityPoint& p) {
    switch (op) {
      case CollisionOperator::BGK: return p.max_mach_bgk;
      case CollisionOperator::TRT: return p.max_mach_trt;
      case CollisionOperator::MRT: return p.max_mach_mrt;
    }
    return nan;
  };
  for (std::size_t k = 1; k < map.size(); ++k) {
    if (tau <= map[k].tau) {
      const double s = (tau - map[k - 1].tau) / (map[k].tau - map[k - 1].tau);
      return value(map[k - 1]) + s * (value(map[k]) - value(map[k - 1]));
    }
  }
  return value(map.back());
}

}  // namespace lbdem::lbm
