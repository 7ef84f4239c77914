// Per-rotor thrust k_F w^2 and drag torque k_M w^2 summed into a body wrench,
// including the rotors' angular momentum (gyroscopic coupling) and the
// reaction torque of spinning rotors up or down (seed 002 eq. 5-7).
#pragma once
#include <Eigen/Core>

#include "kestrel/rigid_body.hpp"
#include "kestrel/vehicle_params.hpp"

namespace kestrel {

// speeds: rotor speeds during the step; accelerations: their rates of change.
BodyWrench rotorWrench(const VehicleParams& p, const Eigen::VectorXd& speeds, const Eigen::VectorXd& accelerations);

}  // namespace kestrel
