#include "kestrel/esc/esc_bank.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

FieldTable<EscBankParams> EscBankParams::fields() {
  using P = EscBankParams;
  return FieldTable<P>()
      .choice("mode", &P::mode, kEscModeNames, Need::kOptional)
      .choice("failsafe", &P::failsafe, kEscFailsafeNames, Need::kOptional)
      .number("watchdog_timeout_s", &P::watchdog_timeout_s, between(0.002, 1.0), Need::kOptional)
      .number("descent_thrust_ratio", &P::descent_thrust_ratio, between(0.5, 1.0), Need::kOptional)
      .number("descent_ramp_s", &P::descent_ramp_s, between(0.0, 5.0), Need::kOptional)
      .number("descent_s", &P::descent_s, between(0.0, 60.0), Need::kOptional);
}

void EscBankParams::validate(ParamCheck& check) const { fields().check(*this, check); }

EscBank::EscBank(const EscSpeedParams& loop, const EscThrustParams& thrust, const EscBankParams& bank, size_t rotors,
                 double dt)
    : loop_params_(loop),
      bank_(bank),
      loops_(rotors, EscSpeedLoop(loop)),
      thrust_loops_(rotors, EscThrustLoop(loop, thrust)),
      last_(rotors),
      commands_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rotors))),
      dt_(dt) {
  held_.thrust = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rotors));
}

EscOutput EscBank::openLoop(double thrust, bool armed) const {
  EscOutput o;
  if (!armed) return o;
  o.speed_setpoint = std::sqrt(std::max(thrust, 0.0) / loop_params_.thrust_coefficient);
  const double c = loop_params_.command_map.commandForSpeed(o.speed_setpoint);
  o.command = std::max(c, loop_params_.idle_command);
  o.saturated = c >= loop_params_.command_map.command_max;
  o.thrust_estimate = std::max(thrust, 0.0);  // open loop: what the map promises
  return o;
}

const Eigen::VectorXd& EscBank::update(const RotorThrustSetpoint& sp, const Eigen::VectorXd& speeds,
                                      double setpoint_age, const Eigen::VectorXd* power) {
  const Eigen::Index n = static_cast<Eigen::Index>(loops_.size());
  tripped_ = setpoint_age > bank_.watchdog_timeout_s;
  bool have = sp.thrust.size() == n;
  if (!tripped_ && have) {
    held_.armed = sp.armed;
    held_.thrust = sp.thrust;  // same size: no allocation
  }
  // Failsafe descend: fly a share of the last fresh setpoint through the
  // normal loops (their state carries over into the return).
  const double since_trip = setpoint_age - bank_.watchdog_timeout_s;
  descending_ = tripped_ && bank_.failsafe == EscFailsafe::kDescend && held_.armed && since_trip < bank_.descent_s;
  const RotorThrustSetpoint& fly = descending_ ? held_ : sp;
  double share = 1.0;
  if (descending_) {
    const double ramp = bank_.descent_ramp_s > 0.0 ? std::min(1.0, since_trip / bank_.descent_ramp_s) : 1.0;
    share = 1.0 - (1.0 - bank_.descent_thrust_ratio) * ramp;
    have = true;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    EscOutput& o = last_[static_cast<size_t>(i)];
    const double thrust = have ? share * fly.thrust[i] : 0.0;
    const bool armed = fly.armed && have;
    if (tripped_ && !descending_) {
      // Failsafe: no stale setpoint reaches the motor; the loop restarts clean.
      loops_[static_cast<size_t>(i)].reset();
      thrust_loops_[static_cast<size_t>(i)].reset();
      o = EscOutput{};
      if (bank_.failsafe == EscFailsafe::kIdle && sp.armed) o.command = loop_params_.idle_command;
    } else if (bank_.mode == EscMode::kOpenLoop) {
      o = openLoop(thrust, armed);
    } else if (bank_.mode == EscMode::kThrust) {
      const double p = power && power->size() == n ? (*power)[i] : 0.0;
      o = thrust_loops_[static_cast<size_t>(i)].update(thrust, speeds[i], p, armed, dt_);
    } else {
      o = loops_[static_cast<size_t>(i)].update(thrust, speeds[i], armed, dt_);
    }
    commands_[i] = o.command;
  }
  return commands_;
}

}  // namespace kestrel
