#include "kestrel/common/rotor_drag_model.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

double RotorDragModel::linearCoefficient(double thrust) const {
  if (!active()) return 0.0;
  return coefficient * std::sqrt(std::max(0.0, thrust) * rotors / thrust_coefficient) / mass;
}

Eigen::Vector3d RotorDragModel::acceleration(double thrust, const Eigen::Vector3d& z_body,
                                             const Eigen::Vector3d& velocity) const {
  if (!active()) return Eigen::Vector3d::Zero();
  return -linearCoefficient(thrust) * (velocity - z_body.dot(velocity) * z_body);
}

}  // namespace kestrel
