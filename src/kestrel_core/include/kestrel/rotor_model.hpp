// Rotor speed response to motor commands: first-order lag towards the
// steady-state speed of the command map, with separate up/down time
// constants, discretised exactly over one step (no step-size instability).
#pragma once
#include <Eigen/Core>

#include "kestrel/vehicle_params.hpp"

namespace kestrel {

class RotorModel {
 public:
  explicit RotorModel(const MotorParams& motor) : motor_(motor) {}

  // Advances one rotor speed [rad/s] over dt under a constant command.
  double step(double speed, double command, double dt) const;

 private:
  MotorParams motor_;
};

}  // namespace kestrel
