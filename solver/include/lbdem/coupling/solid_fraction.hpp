#pragma once
// The solid fraction of the partially saturated method (coupling/psm/scheme.hpp; Noble &
// Torczynski 1998): per node, ε = the exact area of a disc (hydraulic radius) inside the node's
// cell (Bodies::overlap), the owning disc and its velocity u_s = U + ω × (x − R) at the node,
// written into the fluid's list of partially saturated nodes (lbm::PartialSaturation, in node
// order) at every map.
//  - One body per node. Where two discs share a cell (at a contact, or closer than one δx) the
//    node belongs to the disc with the larger overlap (the lower index on a tie) with that
//    disc's ε; the other disc's share of the cell is not seen by the fluid, and its force there
//    is not summed (the gap nodes are under-saturated, so the contact is slightly leaky).
//  - The walls stay solid nodes with bounce-back (Mapping with set_solid_discs(false)): a node a
//    wall covers is never partially saturated. The discs make no solid nodes, so there are no
//    cover/uncover events for them (ε changes smoothly as a disc moves).
#include <cstdint>
#include <vector>

#include "lbdem/collision/psm/partially_saturated.hpp"
#include "lbdem/coupling/bodies.hpp"
#include "lbdem/lattice/fluid.hpp"

namespace lbdem::coupling {

class SolidFraction {
 public:
  SolidFraction(int nx, int ny);

  /// The discs of `bodies` at their current state → `out` (node, ε, u_s; the fluid's momentum
  /// output is left to the step). Nodes that are solid in `fluid` (walls) are skipped.
  void map(const Bodies& bodies, const lbm::Fluid& fluid, lbm::PartialSaturation& out);

  /// The owning body of each node of the last map's list, in the list's order.
  const std::vector<std::int32_t>& owners() const { return owners_; }

 private:
  int nx_, ny_;
  std::vector<double> best_;         // per node: the largest overlap of this map
  std::vector<std::int32_t> owner_;  // per node: its body (valid where stamp_ == epoch_)
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
  std::vector<std::uint32_t> touched_, sort_scratch_;
  std::vector<std::int32_t> owners_;
  // map()'s first pass: each disc's box of cells and, per cell, its overlap (computed in
  // parallel over the discs; the second pass takes them in the plain loop's order).
  struct Box {
    int body, x0, x1, y0, y1;
    std::size_t first;  // index of the box's first cell in overlap_
  };
  std::vector<Box> boxes_;
  std::vector<double> overlap_;
};

}  // namespace lbdem::coupling
