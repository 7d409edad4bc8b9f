#include "lbdem/units/units.hpp"

#include <cmath>

namespace lbdem {

double Units::dx_from_tau(double tau, double dt, double nu) {
  return std::sqrt(3.0 * nu * dt / (tau - 0.5));
}

double Units::sound_speed_si() const {
  return velocity_scale() / std::sqrt(3.0);
}

}  // namespace lbdem
