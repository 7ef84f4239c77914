// Per-rotor thrusts along body +z and drag torques k_M w^2 summed into a body
// wrench ([multicopter_tutorial]'s thrust/torque matrix Gamma for any rotor layout),
// including the rotors' angular momentum J_r sum(spin_i w_i) along body z
// (gyroscopic coupling, [ardrone_backstepping] eq. 5-7) and the reaction torque
// -J_r sum(spin_i w_dot_i) of spinning rotors up or down.
#pragma once
#include <Eigen/Core>

#include "kestrel/model/rigid_body.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

// thrusts: per-rotor thrust [N] (from computeAerodynamics, or k_F w^2);
// extra_drag_torque: aerodynamic torque per rotor beyond k_M w^2 (axial inflow);
// speeds: rotor speeds during the step [rad/s]; accelerations: their rates of change [rad/s^2].
BodyWrench rotorWrench(const VehicleParams& p, const Eigen::VectorXd& thrusts, const Eigen::VectorXd& speeds,
                       const Eigen::VectorXd& accelerations, const Eigen::VectorXd* extra_drag_torque = nullptr);

}  // namespace kestrel
