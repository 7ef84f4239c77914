#include "kestrel/esc/rotor_thrust_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

FieldTable<EscPowerModelParams> EscPowerModelParams::fields() {
  using P = EscPowerModelParams;
  return FieldTable<P>()
      .number("volts_per_command", &P::volts_per_command, positive())
      .number("voltage_max", &P::voltage_max, positive())
      .number("resistance", &P::resistance, positive())
      .number("friction", &P::friction, nonNegative())
      .number("rotor_inertia", &P::rotor_inertia, positive());
}

void EscPowerModelParams::validate(ParamCheck& check, const std::string& prefix) const {
  ParamCheck c(prefix);
  fields().check(*this, c);
  check.merge(c);
}

double EscPowerModelParams::voltage(double command, double command_min) const {
  if (!(command >= command_min)) return 0.0;
  return std::clamp(command * volts_per_command, 0.0, voltage_max);
}

FieldTable<RotorThrustEstimatorParams> RotorThrustEstimatorParams::fields() {
  using P = RotorThrustEstimatorParams;
  return FieldTable<P>()
      .number("torque_coefficient", [](P& p) -> double& { return p.rotor.torque_coefficient; }, finiteOnly())
      .number("rotor_radius", [](P& p) -> double& { return p.rotor.rotor_radius; }, finiteOnly())
      .number("air_density", [](P& p) -> double& { return p.rotor.air_density; }, finiteOnly())
      .number("blade_lift_constant", [](P& p) -> double& { return p.rotor.blade_lift_constant; }, finiteOnly())
      .number("induced_power_factor", [](P& p) -> double& { return p.rotor.induced_power_factor; }, finiteOnly())
      .nest("", &P::motor, EscPowerModelParams::fields())
      .number("filter_time_constant", &P::filter_time_constant, between(1e-3, 1.0))
      .number("observer_time_constant", &P::observer_time_constant, between(1e-3, 10.0))
      .number("acceleration_gate", &P::acceleration_gate, positive())
      .number("axial_velocity_limit", &P::axial_velocity_limit, between(0.5, 50.0), Need::kOptional)
      .number("min_speed", &P::min_speed, nonNegative(), Need::kOptional)
      .number("min_voltage", &P::min_voltage, nonNegative(), Need::kOptional);
}

void RotorThrustEstimatorParams::validate(ParamCheck& check, const std::string& prefix) const {
  // The rotor's own cross-checks (k_P > 0) on top of the table's limits.
  rotor.validate(check, prefix, "thrust_coefficient", prefix + ".torque_coefficient");
  ParamCheck c(prefix);
  fields().check(*this, c);
  check.merge(c);
}

RotorThrustEstimate RotorThrustEstimator::update(double speed, double electrical_power, double voltage, double dt) {
  const double w = std::max(speed, 0.0);
  const EscPowerModelParams& m = p_.motor;
  const bool usable = w >= p_.min_speed && voltage >= p_.min_voltage && std::isfinite(electrical_power);
  RotorAxialFlow model;  // the rotor at (w, v_c_hat) as the estimate ends the tick
  if (usable) {
    const double current = electrical_power / voltage;
    const double shaft = electrical_power - current * current * m.resistance - m.friction * w * w;
    // The model at the estimate, and dP/dv_c there (negative: power falls
    // as the rotor climbs).
    double slope = 0.0;
    model = rotor_.at(w, axial_velocity_, slope);
    const double raw = shaft - model.power;  // still holds J_r w w_dot
    const double energy = 0.5 * m.rotor_inertia * w * w;
    if (!started_) {
      // (Re)start: the filters begin at rest (no residual, no acceleration)
      // and the observer waits until they have seen five time constants of
      // readings, so a spin-up does not reach v_c_hat as a false updraft.
      residual1_ = residual2_ = 0.0;
      energy1_ = energy2_ = energy2_prev_ = energy;
      warmup_left_ = 5.0 * p_.filter_time_constant;
      started_ = true;
    }
    const double g = 1.0 - filter_decay_(-dt / p_.filter_time_constant);
    residual1_ += g * (raw - residual1_);
    residual2_ += g * (residual1_ - residual2_);
    const double e2_prev = energy2_, e2_prev2 = energy2_prev_;
    energy1_ += g * (energy - energy1_);
    energy2_ += g * (energy1_ - energy2_);
    energy2_prev_ = e2_prev;
    // d/dt H(E) = H(J_r w w_dot) at the reading's instant (the power is read
    // at the end of the tick): second-order backward difference, since H
    // commutes with differencing and the first-order one lags half a tick.
    const double accel_power = (3.0 * energy2_ - 4.0 * e2_prev + e2_prev2) / (2.0 * dt);
    residual_ = residual2_ - accel_power;
    // While the rotor accelerates hard the residual is a small difference of
    // large terms (J_r w w_dot reaches 10 W in a thrust step against the
    // 0.1 W per m/s that v_c changes the power by): v_c_hat is held then.
    warmup_left_ -= dt;
    if (slope < 0.0 && warmup_left_ <= 0.0 && std::abs(accel_power) <= p_.acceleration_gate) {
      axial_velocity_ += dt / p_.observer_time_constant * residual_ / slope;
      axial_velocity_ = std::clamp(axial_velocity_, -p_.axial_velocity_limit, p_.axial_velocity_limit);
      model = rotor_.at(w, axial_velocity_);  // the thrust at the moved estimate
    }
  } else {
    // Stopped, idling or no voltage: nothing to learn the inflow from; the
    // filters restart from the next usable reading, v_c_hat is held.
    started_ = false;
    model = rotor_.at(w, axial_velocity_);
  }
  RotorThrustEstimate e;
  e.axial_velocity = axial_velocity_;
  e.power_residual = residual_;
  e.thrust = model.thrust;
  return e;
}

}  // namespace kestrel
