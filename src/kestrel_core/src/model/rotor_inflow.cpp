#include "kestrel/model/rotor_inflow.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

void RotorInflowParams::validate(ParamCheck& check, const std::string& prefix, const std::string& thrust_field,
                                 const std::string& torque_field) const {
  check.positive(thrust_field, thrust_coefficient);
  check.positive(torque_field, torque_coefficient);
  validateRotor(check, prefix);
  if (!check.ok()) return;
  // The profile power k_P must stay positive: the static power k_M w^3 has
  // to cover at least the induced power of momentum theory.
  const double induced = induced_power_factor * std::pow(thrust_coefficient, 1.5) /
                         std::sqrt(2.0 * air_density * M_PI * rotor_radius * rotor_radius);
  if (!(torque_coefficient > induced))
    check.fail(torque_field, "the static power k_M w^3 must exceed the induced power of momentum theory: needs k_M > " +
                                 std::to_string(induced) + " for this k_F, rotor radius, air density and kappa");
}

void RotorInflowParams::validateRotor(ParamCheck& check, const std::string& prefix) const {
  check.inRange(prefix + ".rotor_radius", rotor_radius, 1e-3, 10.0);
  check.inRange(prefix + ".air_density", air_density, 0.01, 10.0);
  check.inRange(prefix + ".blade_lift_constant", blade_lift_constant, 0.0, 1.0);
  check.inRange(prefix + ".induced_power_factor", induced_power_factor, 1.0, 3.0);
}

RotorInflowModel::RotorInflowModel(const RotorInflowParams& p)
    : p_(p), rho_a_(p.air_density * M_PI * p.rotor_radius * p.rotor_radius) {
  const double vi_per_w = std::sqrt(p.thrust_coefficient / (2.0 * rho_a_));  // static v_i / w
  a_ = p.thrust_coefficient + p.blade_lift_constant * vi_per_w;
  kp_ = p.torque_coefficient - p.induced_power_factor * p.thrust_coefficient * vi_per_w;
}

double RotorInflowModel::speedForThrust(double thrust, double axial_velocity) const {
  const double t = std::max(thrust, 0.0);
  if (t == 0.0) return 0.0;
  const double vc = axial_velocity;
  // Momentum: 2 rho A u (u - v_c) = T; blade element: a w^2 - K u w - T = 0.
  const double u = 0.5 * (vc + std::sqrt(vc * vc + 2.0 * t / rho_a_));
  const double ku = p_.blade_lift_constant * u;
  return (ku + std::sqrt(ku * ku + 4.0 * a_ * t)) / (2.0 * a_);
}

double RotorInflowModel::axialVelocityForPower(double speed, double power, double limit) const {
  double lo = -limit, hi = limit;  // power(lo) >= power(hi)
  if (!(power < at(speed, lo).power)) return lo;
  if (!(power > at(speed, hi).power)) return hi;
  for (int k = 0; k < 48; ++k) {  // 2 limit / 2^48: far below any sensor resolution
    const double mid = 0.5 * (lo + hi);
    if (at(speed, mid).power > power) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace kestrel
