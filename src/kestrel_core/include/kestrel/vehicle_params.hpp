// Physical description of a multirotor: rigid body, rotor geometry, rotor
// aerodynamics and the motor command map. The same struct describes the
// simulator's truth and the nominal model that controllers use.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kestrel/param_check.hpp"

namespace kestrel {

struct RotorGeometry {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  // body FLU frame [m]
  int spin{1};  // +1: turns counter-clockwise seen from above (+z body), -1: clockwise
};

// Motor + ESC power stage as the simulator sees it: a command (AR.Drone "n",
// seed 002 eq. 3) maps to a steady-state rotor speed, and the rotor follows
// it with a first-order lag. Commands below command_min stop the motor.
struct MotorParams {
  double speed_per_command{0.724};    // [rad/s per command unit]
  double speed_at_zero_command{125.9};  // [rad/s] (intercept of the linear map)
  double command_min{5.0};            // lowest command that keeps the motor turning
  double command_max{500.0};          // command at which speed saturates
  double time_constant_up{0.02};      // [s] first-order lag when speeding up
  double time_constant_down{0.02};    // [s] first-order lag when slowing down

  double steadySpeed(double command) const;          // rad/s, 0 when stopped
  double commandForSpeed(double speed) const;        // inverse of steadySpeed in range
  double maxSpeed() const { return steadySpeed(command_max); }
  double minSpeed() const { return steadySpeed(command_min); }
  void validate(ParamCheck& check) const;
};

struct VehicleParams {
  std::string name{"vehicle"};
  double mass{1.0};                                    // [kg]
  Eigen::Vector3d inertia_diag{0.01, 0.01, 0.02};      // principal moments Ixx, Iyy, Izz [kg m^2]
  double gravity{9.81};                                // [m/s^2]
  double thrust_coefficient{1e-5};                     // k_F: T = k_F w^2 [N s^2]
  double torque_coefficient{1e-7};                     // k_M: Q = k_M w^2 [N m s^2]
  double rotor_inertia{1e-5};                          // J_r [kg m^2]
  std::vector<RotorGeometry> rotors;
  MotorParams motor;

  Eigen::Matrix3d inertia() const { return inertia_diag.asDiagonal(); }
  size_t rotorCount() const { return rotors.size(); }
  double maxRotorThrust() const;
  double minRotorThrust() const;
  double hoverRotorSpeed() const;  // equal-speed hover, all rotors
  // Refuses non-finite or impossible values; each error names the field and the limit.
  ParamCheck validate() const;
};

}  // namespace kestrel
