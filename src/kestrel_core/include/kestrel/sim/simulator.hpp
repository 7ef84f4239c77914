// The vehicle simulation: rigid body + motors + rotor aerodynamics + ground
// contact, advanced one fixed tick at a time from per-rotor motor commands
// and the world air velocity (wind). It also produces the ideal IMU reading
// (gyro and specific force) of the state it just reached.
//
// One tick k -> k+1:
//  1. each motor advances over the tick under its command (motor_model.hpp);
//     the rotor speeds are then held at their end-of-tick values,
//  2. per-rotor thrusts and the extra aerodynamic force and torque from the
//     state (aerodynamics.hpp): reported at the state of tick k, and
//     re-evaluated at every RK4 stage when an effect is on,
//  3. rotor wrench: thrusts, drag torques k_M w^2, rotor momentum J_r sum(spin w)
//     (gyroscopic term) and the spin-up reaction -J_r sum(spin w_dot) with the
//     tick's mean w_dot (rotor_forces.hpp), plus the aerodynamic force/torque,
//  4. RK4 of the rigid body over the tick; then ground
//     contact, or, in constrained-rig mode, the translation is reset.
// The IMU reads the non-gravitational force per unit mass at the new state:
// rotor thrusts and aerodynamic forces recomputed there (the ground or the
// rig carries the rest while the vehicle rests on it / is mounted on it).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "kestrel/model/aerodynamics.hpp"
#include "kestrel/model/motor_model.hpp"
#include "kestrel/model/rigid_body.hpp"
#include "kestrel/model/vehicle_params.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/loop_messages.hpp"

namespace kestrel {

struct SimulatorOptions {
  double dt{0.001};              // tick length [s]
  double ground_height{0.0};     // world z of the ground plane [m]
  Eigen::Vector3d initial_position{Eigen::Vector3d::Zero()};
  double initial_yaw{0.0};       // [rad]
  double initial_roll{0.0};      // [rad] (ZYX with initial_yaw, initial_pitch)
  double initial_pitch{0.0};     // [rad]
  // [ardrone_backstepping]'s test stand: translation locked (position stays at
  // initial_position, velocity zero), rotation free about the centre of
  // mass; no ground contact. The accelerometer then reads R^T (0, 0, g).
  bool constrained_rig{false};
  void validate(ParamCheck& check) const;
  static FieldTable<SimulatorOptions> fields();  // a scenario's initial state and rig
};

class Simulator {
 public:
  // The motor runs with its load taken from `truth` (VehicleParams::motorWithLoad).
  Simulator(const VehicleParams& truth, const SimulatorOptions& options);

  // Integrates tick k -> k+1 holding the commands (and the wind) constant over
  // the tick. One command per rotor (std::invalid_argument otherwise).
  void step(const Eigen::VectorXd& motor_commands);  // still air
  void step(const Eigen::VectorXd& motor_commands, const Eigen::Vector3d& wind_world);  // wind [m/s], world

  const RigidBodyState& state() const { return state_; }
  const ImuReading& imu() const { return imu_; }
  bool onGround() const { return on_ground_; }
  int64_t tick() const { return tick_; }
  double time() const { return static_cast<double>(tick_) * options_.dt; }
  const VehicleParams& vehicle() const { return truth_; }
  const SimulatorOptions& options() const { return options_; }

  // Per rotor, at the end of the last tick (zero before the first):
  const Eigen::VectorXd& rotorSpeeds() const { return rotor_speeds_; }               // [rad/s]
  const Eigen::VectorXd& rotorSpeedDerivatives() const { return rotor_accel_; }      // tick mean [rad/s^2]
  const Eigen::VectorXd& rotorElectricalPower() const { return rotor_power_; }       // [W], see MotorOutput
  const Eigen::VectorXd& rotorPower() const { return rotor_power_; }                 // same as rotorElectricalPower
  const Eigen::VectorXd& rotorCurrent() const { return rotor_current_; }             // [A]
  const Eigen::VectorXd& rotorVoltage() const { return rotor_voltage_; }             // [V]
  const Eigen::VectorXd& rotorThrusts() const { return aero_.rotor_thrust; }         // applied over the last tick [N]
  // Aerodynamics and total wrench applied over the last tick, and its wind.
  const AeroOutput& aerodynamics() const { return aero_; }
  const BodyWrench& wrench() const { return wrench_; }
  const Eigen::Vector3d& wind() const { return wind_; }

 private:
  // Total wrench at state s with the current rotor speeds and wind; fills `aero`.
  BodyWrench wrenchAt(const RigidBodyState& s, AeroOutput& aero) const;
  // The tick's wrench with only the ground-effect gains re-evaluated at x.
  BodyWrench groundEffectWrenchAt(const RigidBodyState& x) const;
  RigidBodyState integrate(double dt);  // RK4 of the rigid body over one tick
  void settleOnGround();
  void updateImu();

  VehicleParams truth_;
  SimulatorOptions options_;
  RigidBody body_;
  MotorModel motor_;
  RigidBodyState state_;
  Eigen::VectorXd rotor_speeds_;
  Eigen::VectorXd rotor_accel_;
  Eigen::VectorXd rotor_power_;
  Eigen::VectorXd rotor_current_;
  Eigen::VectorXd rotor_voltage_;
  AeroOutput aero_;
  mutable Eigen::VectorXd stage_thrust_;  // scratch: per-rotor thrust at RK4 stages
  AeroOutput stage_aero_;  // scratch: aerodynamics of the end-of-tick state, for the IMU
  BodyWrench wrench_;
  Eigen::Vector3d wind_{Eigen::Vector3d::Zero()};
  ImuReading imu_;
  bool on_ground_{false};
  int64_t tick_{0};
};

}  // namespace kestrel
