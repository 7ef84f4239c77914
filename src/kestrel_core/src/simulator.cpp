#include "kestrel/simulator.hpp"

#include <cmath>

#include "kestrel/rotor_forces.hpp"

namespace kestrel {

void SimulatorOptions::validate(ParamCheck& check) const {
  check.inRange("sim.dt", dt, 1e-5, 0.02);
  check.finite("sim.ground_height", ground_height);
  check.finite("sim.initial_position", initial_position);
  check.finite("sim.initial_yaw", initial_yaw);
  if (std::isfinite(initial_position.z()) && std::isfinite(ground_height) && initial_position.z() < ground_height)
    check.fail("sim.initial_position", "z must be >= sim.ground_height");
}

Simulator::Simulator(const VehicleParams& truth, const SimulatorOptions& options)
    : truth_(truth),
      options_(options),
      body_(truth.mass, truth.inertia(), truth.gravity),
      rotor_model_(truth.motor),
      rotor_speeds_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(truth.rotors.size()))) {
  state_.position = options.initial_position;
  state_.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(options.initial_yaw, Eigen::Vector3d::UnitZ()));
  on_ground_ = options.initial_position.z() <= options.ground_height;
  imu_.specific_force = state_.attitude.conjugate() * Eigen::Vector3d(0.0, 0.0, truth.gravity);
}

void Simulator::step(const Eigen::VectorXd& motor_commands) {
  const double dt = options_.dt;
  Eigen::VectorXd new_speeds(rotor_speeds_.size());
  for (Eigen::Index i = 0; i < rotor_speeds_.size(); ++i)
    new_speeds[i] = rotor_model_.step(rotor_speeds_[i], motor_commands[i], dt);
  const Eigen::VectorXd rotor_accel = (new_speeds - rotor_speeds_) / dt;
  // Rotor speeds are held at their end-of-tick value through the RK4 step;
  // the motor lag (>= 10 ms) is far slower than the 1 ms tick.
  rotor_speeds_ = new_speeds;
  const BodyWrench wrench = rotorWrench(truth_, rotor_speeds_, rotor_accel);

  const double weight = truth_.mass * truth_.gravity;
  const double lift = (state_.attitude * wrench.force_body).z();
  if (on_ground_ && lift <= weight) {
    settleOnGround();
  } else {
    on_ground_ = false;
    state_ = body_.step(state_, wrench, dt);
    if (state_.position.z() <= options_.ground_height) settleOnGround();
  }
  ++tick_;
  updateImu(wrench);
}

// Ground contact: the ground carries whatever the rotors do not, so a landed
// vehicle rests level (keeping its yaw) until thrust exceeds its weight.
void Simulator::settleOnGround() {
  on_ground_ = true;
  state_.position.z() = options_.ground_height;
  state_.velocity.setZero();
  state_.angular_velocity.setZero();
  const Eigen::Vector3d x_axis = state_.attitude * Eigen::Vector3d::UnitX();
  const double yaw = std::atan2(x_axis.y(), x_axis.x());
  state_.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

void Simulator::updateImu(const BodyWrench& wrench) {
  imu_.gyro = state_.angular_velocity;
  if (on_ground_) {
    imu_.specific_force = state_.attitude.conjugate() * Eigen::Vector3d(0.0, 0.0, truth_.gravity);
  } else {
    // An accelerometer measures all non-gravitational force per unit mass.
    imu_.specific_force = wrench.force_body / truth_.mass;
  }
}

}  // namespace kestrel
