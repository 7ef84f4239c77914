#include "kestrel/esc/esc_thrust_loop.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

FieldTable<EscThrustParams> EscThrustParams::fields() {
  using P = EscThrustParams;
  return FieldTable<P>()
      .nest("", &P::estimator, RotorThrustEstimatorParams::fields())
      .number("kp", &P::kp, nonNegative())
      .number("ki", &P::ki, nonNegative());
}

void EscThrustParams::validate(ParamCheck& check) const {
  estimator.validate(check, "thrust_model");
  ParamCheck c("thrust_model");
  c.nonNegative("kp", kp);
  c.nonNegative("ki", ki);
  check.merge(c);
}

void EscThrustLoop::reset() {
  speed_.reset();
  estimator_.reset();
  last_ = RotorThrustEstimate{};
  integral_ = 0.0;
  last_command_ = 0.0;
}

EscOutput EscThrustLoop::update(double thrust_setpoint, double measured_speed, double measured_power, bool armed,
                                double dt) {
  if (!armed) {
    reset();
    return EscOutput{};  // motor stopped
  }
  const double voltage =
      p_.estimator.motor.voltage(last_command_, speed_.params().command_map.command_min);
  if (!std::isfinite(measured_speed)) measured_speed = 0.0;  // the estimator then holds its inflow
  last_ = estimator_.update(measured_speed, measured_power, voltage, dt);
  const double target = std::isfinite(thrust_setpoint) ? std::max(thrust_setpoint, 0.0) : 0.0;
  const double error = target - last_.thrust;
  const double w_ff = estimator_.rotor().speedForThrust(target, last_.axial_velocity);
  const double w_sp = w_ff + p_.kp * error + p_.ki * (integral_ + error * dt);
  EscOutput out = speed_.updateSpeed(w_sp, measured_speed, true, dt);
  // The integral only sees a settled speed loop: while its reference model
  // still moves towards the setpoint the thrust lags by design (the speed
  // loop shapes that transient), and integrating it would come out as
  // overshoot. Nor does it integrate while the speed loop is held at a
  // limit in the error's direction (anti-windup).
  const bool settled = std::abs(speed_.referenceSpeed() - out.speed_setpoint) <= 0.01 * out.speed_setpoint;
  const bool at_top = out.saturated && error > 0.0 && out.command >= speed_.params().command_map.command_max;
  const bool at_bottom = out.saturated && error < 0.0 && out.command <= speed_.params().idle_command;
  if (settled && !at_top && !at_bottom) integral_ += error * dt;
  out.thrust_estimate = last_.thrust;
  out.axial_velocity_estimate = last_.axial_velocity;
  last_command_ = out.command;
  return out;
}

}  // namespace kestrel
