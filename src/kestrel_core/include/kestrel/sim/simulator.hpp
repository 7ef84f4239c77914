// The vehicle simulation: rigid body + motors + rotor aerodynamics + ground
// contact, advanced one fixed tick at a time from per-rotor motor commands
// and the world air velocity (wind). It also produces the ideal IMU reading
// (gyro and specific force) of the state it just reached.
//
// One tick k -> k+1, the commands (and the wind) held over the tick:
//  the rigid body and the rotor speeds (first-order or electromechanical
//  motor states, motor_model.hpp) are integrated together by classical RK4;
//  at every stage the per-rotor thrusts and the aerodynamic force and torque
//  (aerodynamics.hpp: drag, ground effect, axial inflow, whose torque also
//  loads the motors) are evaluated at the stage's state and rotor speeds, and
//  the rotor wrench (rotor_forces.hpp: thrusts, drag torques k_M w^2, rotor
//  momentum J_r sum(spin w), spin-up reaction -J_r sum(spin w_dot) with the
//  stage's w_dot) drives the body. So the step is fourth-order accurate with
//  the motors and drag in the loop (tests/unit/sim/test_integrator_order.cpp).
//  Substeps are taken when a motor is fast against the tick
//  (MotorModel::coupledSubsteps; one for the shipped vehicles at 1 kHz).
//  Ideal motors have no speed state: they jump to the command's speed at the
//  start of the tick, the jump's reaction spread over the tick.
// Ground contact: resting on the ground, the body is held while the rotors
// spin up, until thrust exceeds its weight; in constrained-rig mode the
// translation is held. What the accessors report (thrusts, aerodynamics,
// wrench, IMU) is evaluated at the state the tick reached: the IMU reads the
// non-gravitational force per unit mass there (the ground or the rig carries
// the rest while the vehicle rests on it / is mounted on it).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "kestrel/model/aerodynamics.hpp"
#include "kestrel/model/motor_model.hpp"
#include "kestrel/model/rigid_body.hpp"
#include "kestrel/model/rotor_inflow.hpp"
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
  // Every rotor's speed at the start [rad/s]: 0, stopped (on the ground);
  // a start in the air at the hover speed is a hover already under way.
  double initial_rotor_speed{0.0};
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
  const Eigen::VectorXd& rotorThrusts() const { return aero_.rotor_thrust; }         // at the end of the last tick [N]
  // Aerodynamics and total wrench at the end of the last tick, and its wind.
  const AeroOutput& aerodynamics() const { return aero_; }
  const BodyWrench& wrench() const { return wrench_; }
  const Eigen::Vector3d& wind() const { return wind_; }

 private:
  // What holds the body during a step.
  enum class Motion { kFree, kRig, kHeld };  // kRig: translation held; kHeld: resting on the ground
  // RK4 stage: the body's derivative (into *d; none for a report, d null)
  // and the rotor speed rates at (s, w); fills `aero` and returns the wrench.
  BodyWrench stage(const RigidBodyState& s, const Eigen::VectorXd& w, Motion motion, RigidBodyDerivative* d,
                   Eigen::VectorXd& w_dot, AeroOutput& aero) const;
  // Integrates body and rotor speeds from (state_, rotor_speeds_) over dt
  // into (body, speeds).
  void integrate(Motion motion, double dt, RigidBodyState& body, Eigen::VectorXd& speeds);
  void settleOnGround();

  VehicleParams truth_;
  SimulatorOptions options_;
  RigidBody body_;
  MotorModel motor_;
  RotorInflowModel inflow_;  // built once: the aerodynamics run at every RK4 stage
  RigidBodyState state_;
  Eigen::VectorXd rotor_speeds_;
  Eigen::VectorXd rotor_accel_;
  Eigen::VectorXd rotor_power_;
  Eigen::VectorXd rotor_current_;
  Eigen::VectorXd rotor_voltage_;
  AeroOutput aero_;
  AeroOutput stage_aero_;  // scratch: aerodynamics at RK4 stages
  Eigen::VectorXd commands_;  // this tick's motor commands
  Eigen::VectorXd ideal_rate_;  // ideal motors: the tick's mean w_dot (the jump spread over the tick)
  struct Scratch {
    Eigen::VectorXd w2, w3, w4, r1, r2, r3, r4, end_speeds;
  } scratch_;
  BodyWrench wrench_;
  Eigen::Vector3d wind_{Eigen::Vector3d::Zero()};
  ImuReading imu_;
  bool on_ground_{false};
  int64_t tick_{0};
};

}  // namespace kestrel
