#include "kestrel/rotor_model.hpp"

#include <cmath>

namespace kestrel {

double RotorModel::step(double speed, double command, double dt) const {
  const double target = motor_.steadySpeed(command);
  const double tau = target >= speed ? motor_.time_constant_up : motor_.time_constant_down;
  return target + (speed - target) * std::exp(-dt / tau);
}

}  // namespace kestrel
