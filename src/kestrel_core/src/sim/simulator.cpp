#include "kestrel/sim/simulator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "kestrel/model/rotor_forces.hpp"

namespace kestrel {

FieldTable<SimulatorOptions> SimulatorOptions::fields() {
  using P = SimulatorOptions;
  return FieldTable<P>()
      .vector("initial_position", &P::initial_position, finiteOnly(), Need::kOptional)
      .number("initial_yaw_deg", &P::initial_yaw, finiteOnly(), Need::kOptional, kDegrees)
      .number("initial_roll_deg", &P::initial_roll, between(-180.0, 180.0), Need::kOptional, kDegrees)
      .number("initial_pitch_deg", &P::initial_pitch, between(-90.0, 90.0), Need::kOptional, kDegrees)
      .number("initial_rotor_speed", &P::initial_rotor_speed, between(0.0, 1e4), Need::kOptional)
      .flag("constrained_rig", &P::constrained_rig)
      .number("dt", &P::dt, between(1e-5, 0.02), Need::kDerived)
      .number("ground_height", &P::ground_height, finiteOnly(), Need::kDerived);
}

void SimulatorOptions::validate(ParamCheck& check) const {
  fields().check(*this, check);
  if (!constrained_rig && std::isfinite(initial_position.z()) && std::isfinite(ground_height) &&
      initial_position.z() < ground_height)
    check.fail("initial_position", "z must be >= ground_height (unless constrained_rig)");
}

Simulator::Simulator(const VehicleParams& truth, const SimulatorOptions& options)
    : truth_(truth),
      options_(options),
      body_(truth.mass, truth.inertia(), truth.gravity),
      motor_(truth.motorWithLoad()),
      inflow_(inflowParams(truth.aero.axial_inflow, truth.thrust_coefficient, truth.torque_coefficient)) {
  truth_.syncMotorLoad();
  const Eigen::Index n = static_cast<Eigen::Index>(truth.rotors.size());
  rotor_speeds_.setConstant(n, options.initial_rotor_speed);
  rotor_accel_.setZero(n);
  rotor_power_.setZero(n);
  rotor_current_.setZero(n);
  rotor_voltage_.setZero(n);
  commands_.setZero(n);
  ideal_rate_.setZero(n);
  // Sized now, not on the first tick (the first use).
  for (Eigen::VectorXd* v : {&scratch_.w2, &scratch_.w3, &scratch_.w4, &scratch_.r1, &scratch_.r2, &scratch_.r3,
                             &scratch_.r4, &scratch_.end_speeds})
    v->setZero(n);
  stage_aero_.rotor_thrust.setZero(n);
  stage_aero_.ground_effect_gain.setOnes(n);
  stage_aero_.rotor_inflow_torque.setZero(n);
  state_.position = options.initial_position;
  state_.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(options.initial_yaw, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(options.initial_pitch, Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(options.initial_roll, Eigen::Vector3d::UnitX()));
  on_ground_ = !options.constrained_rig && options.initial_position.z() <= options.ground_height;
  computeAerodynamics(truth_.aero, truth_, inflow_, state_, rotor_speeds_, wind_, options_.ground_height, aero_);
  imu_.specific_force = state_.attitude.conjugate() * Eigen::Vector3d(0.0, 0.0, truth.gravity);
}

void Simulator::step(const Eigen::VectorXd& motor_commands) { step(motor_commands, Eigen::Vector3d::Zero()); }

void Simulator::step(const Eigen::VectorXd& motor_commands, const Eigen::Vector3d& wind_world) {
  if (motor_commands.size() != rotor_speeds_.size())
    throw std::invalid_argument("Simulator::step: " + std::to_string(motor_commands.size()) + " motor commands for " +
                                std::to_string(rotor_speeds_.size()) + " rotors");
  const double dt = options_.dt;
  commands_ = motor_commands;
  wind_ = wind_world;
  if (motor_.params().type == MotorType::kIdeal) {
    for (Eigen::Index i = 0; i < commands_.size(); ++i)
      ideal_rate_[i] = (motor_.params().steadySpeed(commands_[i]) - rotor_speeds_[i]) / dt;
  }
  Eigen::VectorXd& speeds = scratch_.end_speeds;
  RigidBodyState next;
  if (options_.constrained_rig) {
    integrate(Motion::kRig, dt, next, speeds);
  } else {
    bool resting = false;
    if (on_ground_) {
      // Still on the ground: the rotors spin with the body held; it leaves
      // the ground on the tick its thrust exceeds its weight.
      integrate(Motion::kHeld, dt, next, speeds);
      const BodyWrench w = stage(state_, speeds, Motion::kHeld, nullptr, scratch_.r1, stage_aero_);
      resting = (state_.attitude * w.force_body).z() <= truth_.mass * truth_.gravity;
    }
    if (!resting) {
      on_ground_ = false;
      integrate(Motion::kFree, dt, next, speeds);
      if (next.position.z() <= options_.ground_height) on_ground_ = true;
    }
  }
  for (Eigen::Index i = 0; i < speeds.size(); ++i) rotor_accel_[i] = (speeds[i] - rotor_speeds_[i]) / dt;
  state_ = next;
  if (on_ground_) settleOnGround();
  // Report at the state reached: thrusts, aerodynamics, wrench, IMU, power.
  rotor_speeds_.swap(speeds);
  const Eigen::VectorXd& previous = speeds;  // the start-of-tick speeds, after the swap
  wrench_ = stage(state_, rotor_speeds_, Motion::kFree, nullptr, scratch_.r1, aero_);
  for (Eigen::Index i = 0; i < rotor_speeds_.size(); ++i) {
    const MotorOutput o = motor_.output(previous[i], rotor_speeds_[i], commands_[i], dt, aero_.rotor_inflow_torque[i]);
    rotor_power_[i] = o.electrical_power;
    rotor_current_[i] = o.current;
    rotor_voltage_[i] = o.voltage;
  }
  ++tick_;
  imu_.gyro = state_.angular_velocity;
  if (on_ground_ || options_.constrained_rig) {
    // At rest on the ground or on the rig: the support carries the weight.
    imu_.specific_force = state_.attitude.conjugate() * Eigen::Vector3d(0.0, 0.0, truth_.gravity);
  } else {
    // An accelerometer measures all non-gravitational force per unit mass.
    imu_.specific_force = wrench_.force_body / truth_.mass;
  }
}

BodyWrench Simulator::stage(const RigidBodyState& s, const Eigen::VectorXd& w, Motion motion, RigidBodyDerivative* d,
                            Eigen::VectorXd& w_dot, AeroOutput& aero) const {
  computeAerodynamics(truth_.aero, truth_, inflow_, s, w, wind_, options_.ground_height, aero);
  if (motor_.params().type == MotorType::kIdeal) {
    w_dot = ideal_rate_;
  } else {
    for (Eigen::Index i = 0; i < w.size(); ++i) w_dot[i] = motor_.speedRate(w[i], commands_[i], aero.rotor_inflow_torque[i]);
  }
  BodyWrench wrench = rotorWrench(truth_, aero.rotor_thrust, w, w_dot, &aero.rotor_inflow_torque);
  wrench.force_body += aero.force_body;
  wrench.torque_body += aero.torque_body;
  if (!d) return wrench;  // a report: the wrench alone
  *d = body_.derivative(s, wrench);
  if (motion != Motion::kFree) {
    d->velocity.setZero();
    d->acceleration.setZero();
  }
  if (motion == Motion::kHeld) {
    d->attitude_rate.setZero();
    d->angular_acceleration.setZero();
  }
  return wrench;
}

void Simulator::integrate(Motion motion, double dt, RigidBodyState& body, Eigen::VectorXd& speeds) {
  Scratch& x = scratch_;
  const bool ideal = motor_.params().type == MotorType::kIdeal;
  body = state_;
  speeds = rotor_speeds_;
  if (ideal) speeds += dt * ideal_rate_;  // the command's speed, from the start of the tick
  const int n = ideal ? 1 : motor_.coupledSubsteps(dt);
  const double h = dt / n;
  // The speeds of an RK4 stage, kept within the motor's limits.
  const auto advanced = [&](Eigen::VectorXd& out, const Eigen::VectorXd& rate, double step) {
    for (Eigen::Index i = 0; i < speeds.size(); ++i) out[i] = ideal ? speeds[i] : motor_.clampSpeed(speeds[i] + step * rate[i]);
  };
  RigidBodyDerivative k1, k2, k3, k4;
  AeroOutput& aero = stage_aero_;
  for (int sub = 0; sub < n; ++sub) {
    stage(body, speeds, motion, &k1, x.r1, aero);
    advanced(x.w2, x.r1, 0.5 * h);
    stage(RigidBody::advance(body, k1, 0.5 * h), x.w2, motion, &k2, x.r2, aero);
    advanced(x.w3, x.r2, 0.5 * h);
    stage(RigidBody::advance(body, k2, 0.5 * h), x.w3, motion, &k3, x.r3, aero);
    advanced(x.w4, x.r3, h);
    stage(RigidBody::advance(body, k3, h), x.w4, motion, &k4, x.r4, aero);
    body = RigidBody::finish(body, k1, k2, k3, k4, h);
    if (!ideal) {
      for (Eigen::Index i = 0; i < speeds.size(); ++i)
        speeds[i] = motor_.clampSpeed(speeds[i] + h / 6.0 * (x.r1[i] + 2.0 * x.r2[i] + 2.0 * x.r3[i] + x.r4[i]));
    }
  }
  if (motion != Motion::kFree) {
    body.position = state_.position;
    body.velocity = state_.velocity;
  }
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

}  // namespace kestrel
