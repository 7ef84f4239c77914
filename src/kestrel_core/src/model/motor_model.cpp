#include "kestrel/model/motor_model.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

FieldTable<ElectromechanicalParams> ElectromechanicalParams::fields() {
  using P = ElectromechanicalParams;
  return FieldTable<P>()
      .number("volts_per_command", &P::volts_per_command, positive())
      .number("voltage_max", &P::voltage_max, positive())
      .number("back_emf_constant", &P::back_emf_constant, positive())
      .number("resistance", &P::resistance, positive())
      .number("friction", &P::friction, nonNegative(), Need::kOptional)
      .number("speed_max", &P::speed_max, positive(), Need::kOptional);
}

void ElectromechanicalParams::validate(ParamCheck& check, const std::string& prefix) const {
  ParamCheck c(prefix);
  fields().check(*this, c);
  check.merge(c);
}

FieldTable<MotorParams> MotorParams::mapFields() {
  using P = MotorParams;
  return FieldTable<P>()
      .number("speed_per_command", &P::speed_per_command, positive())
      .number("speed_at_zero_command", &P::speed_at_zero_command, finiteOnly())
      .number("command_min", &P::command_min, nonNegative())
      .number("command_max", &P::command_max, finiteOnly())
      .number("time_constant_up", &P::time_constant_up, positive(), Need::kOptional)
      .number("time_constant_down", &P::time_constant_down, positive(), Need::kOptional);
}

namespace {

// Equilibrium of k_e (V - k_e w) / R = k_M w^2 + b w, the positive root of
// k_M w^2 + (b + k_e^2 / R) w - k_e V / R = 0, written without cancellation.
double electromechanicalStaticSpeed(const MotorParams& m, double voltage) {
  const ElectromechanicalParams& e = m.electromechanical;
  const double c = e.back_emf_constant * voltage / e.resistance;
  if (!(c > 0.0)) return 0.0;
  const double b = e.friction + e.back_emf_constant * e.back_emf_constant / e.resistance;
  const double w = 2.0 * c / (b + std::sqrt(b * b + 4.0 * m.load_torque_coefficient * c));
  return std::min(w, e.speed_max);
}

}  // namespace

double MotorParams::steadySpeed(double command) const {
  if (type == MotorType::kElectromechanical) return electromechanicalStaticSpeed(*this, voltage(command));
  return linearSteadySpeed(command);
}

double MotorParams::commandForSpeed(double speed) const {
  if (type == MotorType::kElectromechanical) {
    // Closed-form inverse of the static map: V = k_e w + R (k_M w^2 + b w) / k_e.
    const ElectromechanicalParams& e = electromechanical;
    const double w = std::clamp(speed, 0.0, e.speed_max);
    const double v = e.back_emf_constant * w +
                     e.resistance * (load_torque_coefficient * w * w + e.friction * w) / e.back_emf_constant;
    const double hi = std::min(command_max, e.voltage_max / e.volts_per_command);
    return std::clamp(v / e.volts_per_command, command_min, std::max(hi, command_min));
  }
  const double c = (speed - speed_at_zero_command) / speed_per_command;
  return std::clamp(c, command_min, command_max);
}

void MotorParams::validate(ParamCheck& check) const {
  {
    ParamCheck map("motor");
    mapFields().check(*this, map);
    check.merge(map);
  }
  if (std::isfinite(command_max) && !(command_max > command_min))
    check.fail("motor.command_max", "must be > motor.command_min (" + std::to_string(command_min) + ")");
  check.nonNegative("motor.load_torque_coefficient", load_torque_coefficient);
  check.nonNegative("motor.rotor_inertia", rotor_inertia);
  if (type == MotorType::kElectromechanical) {
    ParamCheck em;
    electromechanical.validate(em, "motor.electromechanical");
    check.merge(em);
    if (!(load_torque_coefficient > 0.0))
      check.fail("motor.load_torque_coefficient",
                 "the electromechanical motor needs the rotor's torque coefficient k_M > 0 as its load");
    if (!(rotor_inertia > 0.0))
      check.fail("motor.rotor_inertia", "the electromechanical motor needs the rotor inertia J_r > 0");
    if (em.ok() && std::isfinite(command_max) && !(voltage(command_max) > 0.0))
      check.fail("motor.electromechanical.volts_per_command", "the voltage at motor.command_max must be > 0 V");
  } else if (std::isfinite(speed_at_zero_command) && std::isfinite(command_min) && speed_per_command > 0 &&
             linearSteadySpeed(command_min) <= 0.0) {
    check.fail("motor.speed_at_zero_command", "speed at motor.command_min must be > 0 rad/s");
  }
}

MotorModel::MotorModel(const MotorParams& p)
    : p_(p), inverse_resistance_(1.0 / p.electromechanical.resistance), inverse_rotor_inertia_(1.0 / p.rotor_inertia) {
  const ElectromechanicalParams& e = p.electromechanical;
  if (p.type == MotorType::kElectromechanical && p.rotor_inertia > 0.0 && e.resistance > 0.0) {
    // d(w_dot)/dw = -(k_e^2 / R + 2 k_M w + b) / J_r, largest at speed_max.
    fastest_rate_ = (e.back_emf_constant * e.back_emf_constant / e.resistance +
                     2.0 * p.load_torque_coefficient * e.speed_max + e.friction) /
                    p.rotor_inertia;
  }
}

int MotorModel::substeps(double dt) const {
  // RK4 is stable for |lambda| h < 2.78; |lambda| h <= 0.5 also keeps it
  // accurate. At least two substeps: the local error (lambda h)^5 / 120 is
  // then below 1e-11 for the AR.Drone motor (lambda dt = 0.024 at 1 ms).
  const double n = std::ceil(fastest_rate_ * dt / 0.5);
  return static_cast<int>(std::clamp(n, 2.0, 100000.0));
}

int MotorModel::coupledSubsteps(double dt) const {
  double rate = fastest_rate_;
  if (p_.type == MotorType::kFirstOrder) rate = 1.0 / std::min(p_.time_constant_up, p_.time_constant_down);
  const double n = std::ceil(rate * dt / 0.5);
  return static_cast<int>(std::clamp(n, 1.0, 100000.0));
}

MotorOutput MotorModel::output(double speed0, double speed1, double command, double dt, double extra_load) const {
  MotorOutput o;
  o.speed = speed1;
  o.speed_derivative = (speed1 - speed0) / dt;
  if (p_.type == MotorType::kElectromechanical) {
    const ElectromechanicalParams& e = p_.electromechanical;
    o.voltage = p_.voltage(command);
    o.current = (o.voltage - e.back_emf_constant * speed1) / e.resistance;
    o.electrical_power = o.voltage * o.current;
  } else {
    o.electrical_power = (p_.load_torque_coefficient * speed1 * speed1 + extra_load) * speed1 +
                         p_.rotor_inertia * (speed1 * speed1 - speed0 * speed0) / (2.0 * dt);
  }
  return o;
}

MotorOutput MotorModel::advance(double speed, double command, double dt, double extra_load) const {
  double w = speed;
  switch (p_.type) {
    case MotorType::kIdeal:
      w = p_.steadySpeed(command);
      break;
    case MotorType::kFirstOrder: {
      const double target = p_.steadySpeed(command);
      const double tau = target >= speed ? p_.time_constant_up : p_.time_constant_down;
      w = target + (speed - target) * std::exp(-dt / tau);
      break;
    }
    case MotorType::kElectromechanical: {
      const double v = p_.voltage(command);
      const int n = substeps(dt);
      const double h = dt / n;
      w = clampSpeed(speed);
      for (int k = 0; k < n; ++k) {
        const double k1 = acceleration(w, v, extra_load);
        const double k2 = acceleration(w + 0.5 * h * k1, v, extra_load);
        const double k3 = acceleration(w + 0.5 * h * k2, v, extra_load);
        const double k4 = acceleration(w + h * k3, v, extra_load);
        w = clampSpeed(w + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
      }
      break;
    }
  }
  return output(speed, w, command, dt, extra_load);
}

}  // namespace kestrel
