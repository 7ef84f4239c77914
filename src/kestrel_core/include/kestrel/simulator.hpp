// The vehicle simulation: rigid body + rotors + ground contact, advanced one
// fixed tick at a time from per-rotor motor commands. It also produces the
// ideal IMU reading (gyro and specific force) of the state it just reached.
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "kestrel/rigid_body.hpp"
#include "kestrel/rotor_model.hpp"
#include "kestrel/vehicle_params.hpp"

namespace kestrel {

struct SimulatorOptions {
  double dt{0.001};              // tick length [s]
  double ground_height{0.0};     // world z of the ground plane [m]
  Eigen::Vector3d initial_position{Eigen::Vector3d::Zero()};
  double initial_yaw{0.0};       // [rad]
  void validate(ParamCheck& check) const;
};

struct ImuReading {
  Eigen::Vector3d gyro{Eigen::Vector3d::Zero()};            // body rate [rad/s]
  Eigen::Vector3d specific_force{Eigen::Vector3d::Zero()};  // accelerometer, body [m/s^2]
};

class Simulator {
 public:
  Simulator(const VehicleParams& truth, const SimulatorOptions& options);

  // Integrates tick k -> k+1 holding the commands constant over the tick.
  void step(const Eigen::VectorXd& motor_commands);

  const RigidBodyState& state() const { return state_; }
  const Eigen::VectorXd& rotorSpeeds() const { return rotor_speeds_; }
  const ImuReading& imu() const { return imu_; }
  bool onGround() const { return on_ground_; }
  int64_t tick() const { return tick_; }
  double time() const { return static_cast<double>(tick_) * options_.dt; }
  const VehicleParams& vehicle() const { return truth_; }
  const SimulatorOptions& options() const { return options_; }

 private:
  void settleOnGround();
  void updateImu(const BodyWrench& wrench);

  VehicleParams truth_;
  SimulatorOptions options_;
  RigidBody body_;
  RotorModel rotor_model_;
  RigidBodyState state_;
  Eigen::VectorXd rotor_speeds_;
  ImuReading imu_;
  bool on_ground_{false};
  int64_t tick_{0};
};

}  // namespace kestrel
