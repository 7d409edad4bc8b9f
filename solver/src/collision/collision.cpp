#include "lbdem/collision/collision.hpp"

namespace lbdem::lbm {

const char* collision_name(CollisionOperator op) {
  switch (op) {
    case CollisionOperator::BGK: return "BGK";
    case CollisionOperator::TRT: return "TRT";
    case CollisionOperator::MRT: return "MRT";
  }
  return "?";
}

}  // namespace lbdem::lbm
