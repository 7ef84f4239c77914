#include "kestrel/esc_speed_loop.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

void EscSpeedParams::validate(ParamCheck& check) const {
  check.positive("esc.thrust_coefficient", thrust_coefficient);
  ParamCheck map;
  command_map.validate(map);
  for (const auto& e : map.errors()) check.fail("esc", e);
  check.nonNegative("esc.kp", kp);
  check.nonNegative("esc.ki", ki);
  if (check.finite("esc.idle_command", idle_command) &&
      (idle_command < command_map.command_min || idle_command > command_map.command_max))
    check.fail("esc.idle_command", "must be in [motor.command_min, motor.command_max] = [" +
                                       std::to_string(command_map.command_min) + ", " +
                                       std::to_string(command_map.command_max) + "]");
}

EscOutput EscSpeedLoop::update(double thrust_setpoint, double measured_speed, bool armed, double dt) {
  EscOutput out;
  if (!armed) {
    reset();
    return out;  // command 0: motor stopped
  }
  if (!have_reference_) {
    reference_ = measured_speed;
    have_reference_ = true;
  }
  const MotorParams& map = p_.command_map;
  const double lo = p_.idle_command;
  const double hi = map.command_max;
  out.speed_setpoint = std::sqrt(std::max(thrust_setpoint, 0.0) / p_.thrust_coefficient);
  const double feed_forward = (out.speed_setpoint - map.speed_at_zero_command) / map.speed_per_command;
  const double error = reference_ - measured_speed;
  const double unclamped = feed_forward + p_.kp * error + p_.ki * (integral_ + error * dt);
  out.command = std::clamp(unclamped, lo, hi);
  out.saturated = out.command != unclamped;
  // Integrate only while the output is not pushed further into a limit.
  if (!out.saturated || (unclamped > hi && error < 0.0) || (unclamped < lo && error > 0.0)) integral_ += error * dt;
  // The speed the motor should reach by the next tick under the (limited)
  // feed-forward, through the identified first-order lag.
  const double target = map.speed_per_command * std::clamp(feed_forward, lo, hi) + map.speed_at_zero_command;
  const double tau = target >= reference_ ? map.time_constant_up : map.time_constant_down;
  reference_ = target + (reference_ - target) * std::exp(-dt / tau);
  return out;
}

}  // namespace kestrel
