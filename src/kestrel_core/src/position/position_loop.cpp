#include "kestrel/position/position_loop.hpp"

#include <algorithm>

#include "kestrel/common/so3.hpp"
#include "kestrel/model/aerodynamics.hpp"

namespace kestrel {

namespace {

// The envelope's part that is the law's and the vehicle's: a reference past
// the law's limits cannot be tracked (the law clips its command to them).
FlightEnvelope lawLimits(const VehicleParams& nominal, const PdPositionParams& law) {
  FlightEnvelope e;
  e.max_horizontal_accel = law.max_horizontal_accel;
  e.max_up_accel = law.max_up_accel;
  e.max_down_accel = law.max_down_accel;
  e.max_tilt = law.max_tilt;
  e.max_thrust_accel = nominal.maxRotorThrust() * static_cast<double>(nominal.rotorCount()) / nominal.mass;
  e.gravity = nominal.gravity;
  return e;
}

}  // namespace

PositionLoop::PositionLoop(const VehicleParams& nominal, const PdPositionParams& law, const SupervisorParams& sup,
                           double dt, int decimation)
    : supervisor_(sup, lawLimits(nominal, law)),
      law_(makePositionLaw(law, nominal.mass, nominal.gravity,
                           nominal.minRotorThrust() * static_cast<double>(nominal.rotorCount()),
                           nominal.maxRotorThrust() * static_cast<double>(nominal.rotorCount()),
                           rotorDragModel(nominal))),
      dt_(dt),
      decimation_(decimation < 1 ? 1 : decimation),
      disturbance_(law.disturbance) {}

CommandResult PositionLoop::resumeInFlight(const StateEstimate& x) {
  if (!x.valid) return {false, "resume in flight refused: no valid estimate"};
  CommandResult r = supervisor_.resumeInFlight(x.position, yawOf(x.attitude));
  if (r.accepted) mission_.reset();
  return r;
}

void PositionLoop::retune(const PdPositionParams& p) {
  law_->retune(p);
  disturbance_.retune(p.disturbance);
}

AttitudeSetpoint PositionLoop::update(int64_t tick, const StateEstimate& x) {
  const double t = static_cast<double>(tick) * dt_;
  // Between position ticks the held command is current; without a valid
  // estimate (none yet, or the predictor's horizon past its limit) it is
  // not: it keeps the stamp of when it was computed, so the attitude loop
  // sees it age and flies its setpoint-loss descent (docs/safety.md).
  if (tick % decimation_ != 0) {
    if (have_estimate_) held_.stamp = t;
    return held_;
  }
  if (!x.valid) {
    have_estimate_ = false;
    // No estimate: disarmed stays disarmed; an armed vehicle keeps its last command, ageing.
    if (!supervisor_.armed()) held_ = AttitudeSetpoint{t, false, 0.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()};
    return held_;
  }
  have_estimate_ = true;
  held_.stamp = t;
  // The model-error estimate moves with every motion-capture innovation and
  // lags a changing disturbance: condition it before it reaches the thrust
  // command (disturbance_filter.hpp).
  disturbance_.update(x.external_acceleration, dt_ * decimation_);
  PositionEstimate e{x.position, x.velocity, x.attitude, disturbance_.acceleration(), disturbance_.rate()};
  if (mission_) mission_->update(t, supervisor_);
  // The reference is taken for the time the state is for when that is ahead
  // of now: the predictor hands on the state at the moment this command will
  // act (now + uplink delay), and comparing it with the reference of now
  // would cost v * delay of tracking error. A state not ahead of now (no
  // prediction) is compared with the reference of now.
  const double t_ref = x.stamp > t ? x.stamp : t;
  reference_time_ = t_ref;
  const PositionReference& ref = supervisor_.update(t_ref, e, dt_ * decimation_);
  held_.armed = supervisor_.armed();
  if (held_.armed && !supervisor_.idleOnGround()) {
    last_cmd_ = law_->update(e, ref, dt_ * decimation_);
    held_.thrust = last_cmd_.thrust;
    held_.attitude = last_cmd_.attitude;
    held_.angular_velocity = last_cmd_.angular_velocity;
    held_.angular_acceleration = last_cmd_.angular_acceleration;
  } else {
    law_->reset();
    disturbance_.reset();
    held_.thrust = 0.0;
    held_.attitude = x.attitude;
    held_.angular_velocity.setZero();
    held_.angular_acceleration.setZero();
  }
  held_.mode = setpoint_mode_;
  if (setpoint_mode_ == AttitudeSetpointMode::kThrustVectorYaw) {
    // The same command stated as a thrust vector and a heading.
    held_.thrust_vector = held_.attitude * Eigen::Vector3d(0.0, 0.0, held_.thrust);
    held_.yaw = yawOf(held_.attitude);
  }
  held_.mocap_valid = x.measured_valid;
  held_.mocap_stamp = x.measured_stamp;
  held_.mocap_attitude = x.measured_attitude;
  return held_;
}

}  // namespace kestrel
