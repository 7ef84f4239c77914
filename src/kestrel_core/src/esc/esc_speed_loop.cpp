#include "kestrel/esc/esc_speed_loop.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

FieldTable<EscSpeedParams> EscSpeedParams::fields() {
  using P = EscSpeedParams;
  return FieldTable<P>()
      .number("thrust_coefficient", &P::thrust_coefficient, positive())
      .nest("", &P::command_map, MotorParams::mapFields())
      .number("motor_time_constant", &P::motor_time_constant, between(1e-3, 1.0))
      .number("kp", &P::kp, nonNegative())
      .number("ki", &P::ki, nonNegative())
      .number("idle_command", &P::idle_command, finiteOnly());
}

void EscSpeedParams::validate(ParamCheck& check) const {
  fields().check(*this, check);
  if (std::isfinite(command_map.command_max) && !(command_map.command_max > command_map.command_min))
    check.fail("command_max", "must be > command_min (" + std::to_string(command_map.command_min) + ")");
  if (std::isfinite(idle_command) && (idle_command < command_map.command_min || idle_command > command_map.command_max))
    check.fail("idle_command", "must be in [command_min, command_max] = [" + std::to_string(command_map.command_min) +
                                   ", " + std::to_string(command_map.command_max) + "]");
}

EscOutput EscSpeedLoop::update(double thrust_setpoint, double measured_speed, bool armed, double dt) {
  const double thrust = std::isfinite(thrust_setpoint) ? std::max(thrust_setpoint, 0.0) : 0.0;
  EscOutput out = updateSpeed(std::sqrt(thrust / p_.thrust_coefficient), measured_speed, armed, dt);
  out.thrust_estimate = p_.thrust_coefficient * measured_speed * measured_speed;
  return out;
}

EscOutput EscSpeedLoop::updateSpeed(double speed_setpoint, double measured_speed, bool armed, double dt) {
  EscOutput out;
  if (!armed) {
    reset();
    return out;  // command 0: motor stopped
  }
  // A non-finite reading or setpoint never reaches the motor: read as zero
  // (the loop then holds idle).
  if (!std::isfinite(measured_speed)) measured_speed = 0.0;
  if (!std::isfinite(speed_setpoint)) speed_setpoint = 0.0;
  if (!have_reference_) {
    reference_ = measured_speed;
    have_reference_ = true;
  }
  const MotorParams& map = p_.command_map;
  const double lo = p_.idle_command;
  const double hi = map.command_max;
  out.speed_setpoint = std::max(speed_setpoint, 0.0);
  // The reference model: from its speed now towards the reachable setpoint
  // through the desired first-order response (time_constant_up/down).
  const double static_ff = (out.speed_setpoint - map.speed_at_zero_command) / map.speed_per_command;
  const double target = map.speed_per_command * std::clamp(static_ff, lo, hi) + map.speed_at_zero_command;
  const bool up = target >= reference_;
  const double tau = up ? map.time_constant_up : map.time_constant_down;
  const double next = target + (reference_ - target) * (up ? reference_decay_up_ : reference_decay_down_)(-dt / tau);
  // Feed-forward by plant inversion: the static speed towards which the
  // identified first-order motor (motor_time_constant) goes from the
  // reference's speed now to its speed at the next tick. With the motor as
  // fast as the reference model this is the setpoint itself.
  const double a = motor_decay_(-dt / p_.motor_time_constant);
  const double w_star = (next - reference_ * a) / (1.0 - a);
  // A setpoint outside the reachable range keeps its excess, so the command
  // stays pinned at the limit (idle for zero thrust, full for too much).
  const double excess = static_ff - std::clamp(static_ff, lo, hi);
  const double feed_forward = (w_star - map.speed_at_zero_command) / map.speed_per_command + excess;
  const double error = reference_ - measured_speed;
  const double unclamped = feed_forward + p_.kp * error + p_.ki * (integral_ + error * dt);
  out.command = std::clamp(unclamped, lo, hi);
  out.saturated = out.command != unclamped;
  // Integrate only while the output is not pushed further into a limit.
  if (!out.saturated || (unclamped > hi && error < 0.0) || (unclamped < lo && error > 0.0)) integral_ += error * dt;
  // While the command is at a limit the motor is doing all it can (a
  // voltage-limited transient): the reference model restarts from the
  // measured speed instead of running ahead of it, so no tracking error
  // piles up to come out as overshoot.
  const bool held = (unclamped > hi && target > measured_speed) || (unclamped < lo && target < measured_speed);
  reference_ = held ? measured_speed : next;
  return out;
}

}  // namespace kestrel
