// Physical description of a multirotor: rigid body, rotor geometry, rotor
// aerodynamics (primary k_F w^2 / k_M w^2 and the secondary effects of
// aerodynamics.hpp) and the motor (motor_model.hpp). The same struct
// describes the simulator's truth and the nominal model that controllers use.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kestrel/model/aerodynamics.hpp"
#include "kestrel/model/motor_model.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"

namespace kestrel {

struct RotorGeometry {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  // body FLU frame [m]
  int spin{1};  // +1: turns counter-clockwise seen from above (+z body), -1: clockwise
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
  AeroParams aero;                                     // secondary aerodynamics, all off by default

  Eigen::Matrix3d inertia() const { return inertia_diag.asDiagonal(); }
  size_t rotorCount() const { return rotors.size(); }
  // The motor with its load taken from this vehicle (load_torque_coefficient =
  // torque_coefficient, rotor_inertia = rotor_inertia): what the simulator runs.
  MotorParams motorWithLoad() const;
  // Copies the vehicle's k_M and J_r into `motor` (loadVehicle calls it), so
  // that motor.steadySpeed / commandForSpeed used on their own are right.
  void syncMotorLoad() { motor = motorWithLoad(); }
  double maxRotorThrust() const;  // k_F w^2 at motor.command_max, in free air
  double minRotorThrust() const;  // k_F w^2 at motor.command_min, in free air
  double hoverRotorSpeed() const;  // equal-speed hover, all rotors, free air
  // Refuses non-finite or impossible values; each error names the field and the limit.
  ParamCheck validate() const;
  // The file's scalar fields (name, inertia, rotors, motor and aerodynamics
  // have their own blocks).
  static FieldTable<VehicleParams> fields();
};

}  // namespace kestrel
