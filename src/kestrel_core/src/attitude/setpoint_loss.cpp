#include "kestrel/attitude/setpoint_loss.hpp"

#include <algorithm>
#include <cmath>

#include "kestrel/common/so3.hpp"

namespace kestrel {

FieldTable<SetpointLossParams> SetpointLossParams::fields() {
  using P = SetpointLossParams;
  return FieldTable<P>()
      .number("timeout_s", &P::timeout_s, between(0.01, 5.0))
      .number("descent_rate", &P::descent_rate, between(0.05, 3.0))
      .number("speed_gain", &P::speed_gain, between(0.1, 20.0))
      .number("max_accel", &P::max_accel, between(0.1, 9.0))
      .number("motors_off_s", &P::motors_off_s, between(0.5, 600.0))
      .number("blend_s", &P::blend_s, between(0.0, 5.0));
}

void SetpointLossParams::validate(ParamCheck& check) const { fields().check(*this, check); }

const AttitudeSetpoint& SetpointLossFallback::apply(const AttitudeSetpoint& sp, double t,
                                                    const Eigen::Quaterniond& attitude,
                                                    const Eigen::Vector3d& specific_force, double dt) {
  const bool lost = sp.armed && t - sp.stamp > p_.timeout_s;
  if (lost && !active_) {
    active_ = true;
    ++activations_;
    since_ = t;
    vz_ = 0.0;
    yaw_ = sp.mode == AttitudeSetpointMode::kThrustVectorYaw ? sp.yaw : yawOf(sp.attitude);
  }
  if (!lost) active_ = false;
  const double step = p_.blend_s > 0.0 ? dt / p_.blend_s : 1.0;
  weight_ = std::clamp(weight_ + (active_ ? step : -step), 0.0, 1.0);
  if (!active_ && weight_ <= 0.0) return sp;

  // The setpoint as attitude and collective thrust, whatever its mode.
  Eigen::Quaterniond sp_attitude = sp.attitude;
  double sp_thrust = sp.thrust;
  if (sp.mode == AttitudeSetpointMode::kThrustVectorYaw) {
    sp_thrust = sp.thrust_vector.norm();
    sp_attitude = attitudeOfThrustVector(sp.thrust_vector, sp.yaw);
  }
  // Level, the last heading; thrust for the descent rate on the
  // accelerometer's vertical speed.
  if (active_) vz_ += ((attitude * specific_force).z() - g_) * dt;
  const double accel = std::clamp(p_.speed_gain * (-p_.descent_rate - vz_), -p_.max_accel, p_.max_accel);
  const double fallback_thrust = mass_ * (g_ + accel);
  const Eigen::Quaterniond level(Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()));

  out_ = sp;
  out_.mode = AttitudeSetpointMode::kAttitudeThrust;
  out_.armed = sp.armed && !(active_ && t - since_ >= p_.motors_off_s);
  out_.attitude = sp_attitude.slerp(weight_, level).normalized();
  out_.thrust = (1.0 - weight_) * sp_thrust + weight_ * fallback_thrust;
  out_.angular_velocity = (1.0 - weight_) * sp.angular_velocity;
  out_.angular_acceleration = (1.0 - weight_) * sp.angular_acceleration;
  return out_;
}

}  // namespace kestrel
