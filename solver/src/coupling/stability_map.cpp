// The compiled coupling stability map (coupling/stability_map.hpp). Values:
// reference-data/coupling_stability/map_<scheme>.csv, measured by verification/coupling_stability.
#include "lbdem/coupling/stability_map.hpp"

#include <algorithm>
#include <iterator>
#include <vector>

namespace lbdem::coupling {
namespace {

constexpr Scheme N = Scheme::NonShellBounceBack, G = Scheme::GalileanInvariant, P = Scheme::PartiallySaturated,
                 L = Scheme::LaddShell;
constexpr CouplingStabilityPoint kMap[] = {
#include "stability_map_table.inc"
};

/// The grid values a ∈ [lo, hi] lies between (one value when a is one of them), or none.
bool bracket(std::vector<double> grid, double a, double& lo, double& hi) {
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  if (grid.empty() || !(a >= grid.front()) || !(a <= grid.back())) return false;
  const auto up = std::lower_bound(grid.begin(), grid.end(), a);
  hi = *up;
  lo = *up == a ? a : *std::prev(up);
  return true;
}

}  // namespace

std::span<const CouplingStabilityPoint> coupling_stability_map() { return {kMap, std::size(kMap)}; }

CouplingMapCell coupling_map_cell(Scheme scheme, int force_averaging, double density_ratio, double tau) {
  CouplingMapCell cell;
  std::vector<double> ratios, taus;
  for (const auto& p : kMap)
    if (p.scheme == scheme && p.force_averaging == force_averaging)
      ratios.push_back(p.density_ratio), taus.push_back(p.tau);
  if (!bracket(ratios, density_ratio, cell.ratio_low, cell.ratio_high) ||
      !bracket(taus, tau, cell.tau_low, cell.tau_high))
    return cell;
  cell.measured = true;
  for (const auto& p : kMap) {
    if (p.scheme != scheme || p.force_averaging != force_averaging) continue;
    const bool r = p.density_ratio == cell.ratio_low || p.density_ratio == cell.ratio_high;
    const bool t = p.tau == cell.tau_low || p.tau == cell.tau_high;
    if (!r || !t) continue;
    ++cell.corners;
    cell.unstable += p.stable ? 0 : 1;
  }
  return cell;
}

}  // namespace lbdem::coupling
