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
      motor_(truth.motorWithLoad()) {
  truth_.syncMotorLoad();
  const Eigen::Index n = static_cast<Eigen::Index>(truth.rotors.size());
  rotor_speeds_.setZero(n);
  rotor_accel_.setZero(n);
  rotor_power_.setZero(n);
  rotor_current_.setZero(n);
  rotor_voltage_.setZero(n);
  stage_thrust_.setZero(n);
  // Sized now, not on the first tick airborne (the first use).
  stage_aero_.rotor_thrust.setZero(n);
  stage_aero_.ground_effect_gain.setOnes(n);
  stage_aero_.rotor_inflow_torque.setZero(n);
  state_.position = options.initial_position;
  state_.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(options.initial_yaw, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(options.initial_pitch, Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(options.initial_roll, Eigen::Vector3d::UnitX()));
  on_ground_ = !options.constrained_rig && options.initial_position.z() <= options.ground_height;
  computeAerodynamics(truth_.aero, truth_, state_, rotor_speeds_, wind_, options_.ground_height, aero_);
  imu_.specific_force = state_.attitude.conjugate() * Eigen::Vector3d(0.0, 0.0, truth.gravity);
}

void Simulator::step(const Eigen::VectorXd& motor_commands) { step(motor_commands, Eigen::Vector3d::Zero()); }

void Simulator::step(const Eigen::VectorXd& motor_commands, const Eigen::Vector3d& wind_world) {
  if (motor_commands.size() != rotor_speeds_.size())
    throw std::invalid_argument("Simulator::step: " + std::to_string(motor_commands.size()) + " motor commands for " +
                                std::to_string(rotor_speeds_.size()) + " rotors");
  const double dt = options_.dt;
  for (Eigen::Index i = 0; i < rotor_speeds_.size(); ++i) {
    // The inflow torque of the previous tick's state loads the motor (one
    // tick of lag; the motor's own time constant is tens of ms).
    const MotorOutput o = motor_.advance(rotor_speeds_[i], motor_commands[i], dt, aero_.rotor_inflow_torque[i]);
    rotor_speeds_[i] = o.speed;
    rotor_accel_[i] = o.speed_derivative;
    rotor_power_[i] = o.electrical_power;
    rotor_current_[i] = o.current;
    rotor_voltage_[i] = o.voltage;
  }
  wind_ = wind_world;
  // Rotor speeds are held at their end-of-tick value through the RK4 step
  // (the motors' time constants, tens of ms, are far slower than the tick).
  wrench_ = wrenchAt(state_, aero_);

  if (options_.constrained_rig) {
    state_ = integrate(dt);
    state_.position = options_.initial_position;
    state_.velocity.setZero();
  } else {
    const double weight = truth_.mass * truth_.gravity;
    const double lift = (state_.attitude * wrench_.force_body).z();
    if (on_ground_ && lift <= weight) {
      settleOnGround();
    } else {
      on_ground_ = false;
      state_ = integrate(dt);
      if (state_.position.z() <= options_.ground_height) settleOnGround();
    }
  }
  ++tick_;
  updateImu();
}

BodyWrench Simulator::wrenchAt(const RigidBodyState& s, AeroOutput& aero) const {
  computeAerodynamics(truth_.aero, truth_, s, rotor_speeds_, wind_, options_.ground_height, aero);
  BodyWrench w = rotorWrench(truth_, aero.rotor_thrust, rotor_speeds_, rotor_accel_, &aero.rotor_inflow_torque);
  w.force_body += aero.force_body;
  w.torque_body += aero.torque_body;
  return w;
}

RigidBodyState Simulator::integrate(double dt) {
  // Ground effect is the aerodynamic force that changes fast with the state
  // (a stiff spring in height near the ground): it follows the RK4 stages,
  // so an undamped hover over the ground does not gain energy. Drag and
  // axial inflow, smooth in velocity, are held at their start-of-tick value
  // through the step, like the rotor speeds.
  if (!truth_.aero.ground_effect.enabled) return body_.step(state_, wrench_, dt);
  return body_.step(state_, wrench_, [this](const RigidBodyState& x) { return groundEffectWrenchAt(x); }, dt);
}

BodyWrench Simulator::groundEffectWrenchAt(const RigidBodyState& x) const {
  const Eigen::Matrix3d rot = x.attitude.toRotationMatrix();
  for (Eigen::Index i = 0; i < stage_thrust_.size(); ++i) {
    const Eigen::Vector3d& r = truth_.rotors[static_cast<size_t>(i)].position;
    const double gain = groundEffectGain(truth_.aero.ground_effect, (x.position + rot * r).z() - options_.ground_height);
    stage_thrust_[i] = aero_.rotor_thrust[i] * gain / aero_.ground_effect_gain[i];
  }
  BodyWrench w = rotorWrench(truth_, stage_thrust_, rotor_speeds_, rotor_accel_, &aero_.rotor_inflow_torque);
  w.force_body += aero_.force_body;
  w.torque_body += aero_.torque_body;
  return w;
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

void Simulator::updateImu() {
  imu_.gyro = state_.angular_velocity;
  if (on_ground_ || options_.constrained_rig) {
    // At rest on the ground or on the rig: the support carries the weight.
    imu_.specific_force = state_.attitude.conjugate() * Eigen::Vector3d(0.0, 0.0, truth_.gravity);
  } else if (!truth_.aero.anyEnabled()) {
    // An accelerometer measures all non-gravitational force per unit mass.
    imu_.specific_force = wrench_.force_body / truth_.mass;
  } else {
    // Same, with the aerodynamics of the state just reached.
    imu_.specific_force = wrenchAt(state_, stage_aero_).force_body / truth_.mass;
  }
}

}  // namespace kestrel
