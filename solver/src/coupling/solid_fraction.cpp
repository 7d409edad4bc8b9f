// Discs → the partially saturated nodes: ε from the exact overlap area, one owner per node
// (coupling/solid_fraction.hpp).
#include "lbdem/coupling/solid_fraction.hpp"

#include <algorithm>
#include <cmath>

namespace lbdem::coupling {

SolidFraction::SolidFraction(int nx, int ny) : nx_(nx), ny_(ny) {
  const std::size_t nodes = std::size_t(nx_) * std::size_t(ny_);
  best_.assign(nodes, 0.0);
  owner_.assign(nodes, -1);
  stamp_.assign(nodes, 0u);
}

namespace {
/// Sorts distinct 32-bit keys ascending: least-significant-digit radix sort, four passes of one
/// byte (O(n); std::sort of the ~150k touched nodes of 576 discs was 7 % of a psm step).
void radix_sort(std::vector<std::uint32_t>& keys, std::vector<std::uint32_t>& scratch) {
  scratch.resize(keys.size());
  for (int shift = 0; shift < 32; shift += 8) {
    std::size_t count[257] = {};
    for (const std::uint32_t k : keys) ++count[((k >> shift) & 0xFFu) + 1];
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (const std::uint32_t k : keys) scratch[count[(k >> shift) & 0xFFu]++] = k;
    keys.swap(scratch);
  }
}
}  // namespace

void SolidFraction::map(const Bodies& bodies, const lbm::Fluid& fluid, lbm::PartialSaturation& out) {
  if (++epoch_ == 0) {  // wrapped: clear the stamps once every 2³² maps
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    epoch_ = 1;
  }
  touched_.clear();
  // First pass: the overlap of every cell [x − ½, x + ½] that can meet a disc, in parallel over
  // the discs (each writes its own slice; Bodies::overlap is exact and pure).
  boxes_.clear();
  std::size_t cells = 0;
  for (int b = 0; b < bodies.size(); ++b) {
    const Bodies::Body& o = bodies[b];
    if (o.shape != Bodies::Shape::Disc) continue;
    const int x0 = std::max(0, int(std::ceil(o.cx - o.radius - 0.5)));
    const int x1 = std::min(nx_ - 1, int(std::floor(o.cx + o.radius + 0.5)));
    const int y0 = std::max(0, int(std::ceil(o.cy - o.radius - 0.5)));
    const int y1 = std::min(ny_ - 1, int(std::floor(o.cy + o.radius + 0.5)));
    if (x0 > x1 || y0 > y1) continue;
    boxes_.push_back({b, x0, x1, y0, y1, cells});
    cells += std::size_t(x1 - x0 + 1) * std::size_t(y1 - y0 + 1);
  }
  overlap_.resize(cells);
  const auto n_boxes = static_cast<std::ptrdiff_t>(boxes_.size());
#pragma omp parallel for schedule(dynamic, 4) if (cells > 16384)
  for (std::ptrdiff_t i = 0; i < n_boxes; ++i) {
    const Box& q = boxes_[std::size_t(i)];
    std::size_t k = q.first;
    for (int y = q.y0; y <= q.y1; ++y)
      for (int x = q.x0; x <= q.x1; ++x) overlap_[k++] = bodies.overlap(q.body, x, y);
  }
  // Second pass, serial, in the plain loop's order (discs, then rows, then columns).
  for (const Box& q : boxes_) {
    const int b = q.body;
    std::size_t k = q.first;
    for (int y = q.y0; y <= q.y1; ++y)
      for (int x = q.x0; x <= q.x1; ++x) {
        const double e = overlap_[k++];
        if (!(e > 0.0) || fluid.is_solid(x, y)) continue;
        const std::size_t n = std::size_t(x) + std::size_t(nx_) * std::size_t(y);
        if (stamp_[n] != epoch_) {
          stamp_[n] = epoch_;
          best_[n] = e;
          owner_[n] = b;
          touched_.push_back(std::uint32_t(n));
        } else if (e > best_[n]) {  // the larger overlap owns the node (lower index on a tie)
          best_[n] = e;
          owner_[n] = b;
        }
      }
  }
  radix_sort(touched_, sort_scratch_);  // distinct nodes (stamped), ascending as std::sort
  out.node = touched_;
  out.solid_fraction.resize(touched_.size());
  out.velocity.resize(touched_.size());
  owners_.resize(touched_.size());
  for (std::size_t k = 0; k < touched_.size(); ++k) {
    const std::uint32_t n = touched_[k];
    const int x = int(n % std::uint32_t(nx_)), y = int(n / std::uint32_t(nx_));
    out.solid_fraction[k] = best_[n];
    out.velocity[k] = bodies.velocity(owner_[n], x, y);
    owners_[k] = owner_[n];
  }
}

}  // namespace lbdem::coupling
