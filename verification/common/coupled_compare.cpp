// The incremental map against the reference path, bit for bit (coupled_compare.hpp).
#include "coupled_compare.hpp"

namespace lbdem::verify {

bool same_coupled_state(Simulation& fast, Simulation& plain) {
  const auto *a = fast.coupler(), *b = plain.coupler();
  if (a->covered_last_map() != b->covered_last_map() || a->uncovered_last_map() != b->uncovered_last_map() ||
      a->bodies().size() != b->bodies().size() || a->link_loads().size() != b->link_loads().size() ||
      a->boundary_force()[0] != b->boundary_force()[0] || a->boundary_force()[1] != b->boundary_force()[1])
    return false;
  for (std::size_t i = 0; i < a->link_loads().size(); ++i) {
    const auto &la = a->link_loads()[i], &lb = b->link_loads()[i];
    const auto &ia = a->impulse_loads()[i], &ib = b->impulse_loads()[i];
    if (la.fx != lb.fx || la.fy != lb.fy || la.torque != lb.torque || ia.fx != ib.fx || ia.fy != ib.fy ||
        ia.torque != ib.torque)
      return false;
  }
  for (const bool walls : {false, true}) {
    const auto& la = walls ? fast.fluid()->wall_links() : fast.fluid()->boundary_links();
    const auto& lb = walls ? plain.fluid()->wall_links() : plain.fluid()->boundary_links();
    if (la.size() != lb.size()) return false;
    for (std::size_t k = 0; k < la.size(); ++k)
      if (la[k].x != lb[k].x || la[k].y != lb[k].y || la[k].direction != lb[k].direction ||
          la[k].target != lb[k].target || fast.fluid()->link_velocity(la[k]) != plain.fluid()->link_velocity(lb[k]))
        return false;
  }
  const auto* fa = fast.fluid();
  const auto* fb = plain.fluid();
  for (int y = 0; y < fa->ny(); ++y)
    for (int x = 0; x < fa->nx(); ++x) {
      if (fa->is_solid(x, y) != fb->is_solid(x, y)) return false;
      for (int i = 0; i < 9; ++i)
        if (fa->population(x, y, i) != fb->population(x, y, i)) return false;
    }
  return true;
}

}  // namespace lbdem::verify
