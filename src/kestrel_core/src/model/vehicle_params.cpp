#include "kestrel/model/vehicle_params.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

MotorParams VehicleParams::motorWithLoad() const {
  MotorParams m = motor;
  m.load_torque_coefficient = torque_coefficient;
  m.rotor_inertia = rotor_inertia;
  return m;
}

double VehicleParams::maxRotorThrust() const {
  const double w = motorWithLoad().maxSpeed();
  return thrust_coefficient * w * w;
}

double VehicleParams::minRotorThrust() const {
  const double w = motorWithLoad().minSpeed();
  return thrust_coefficient * w * w;
}

double VehicleParams::hoverRotorSpeed() const {
  return std::sqrt(mass * gravity / (thrust_coefficient * static_cast<double>(rotors.size())));
}

FieldTable<VehicleParams> VehicleParams::fields() {
  using P = VehicleParams;
  return FieldTable<P>()
      .number("mass", &P::mass, positive())
      .number("gravity", &P::gravity, positive(), Need::kOptional)
      .number("thrust_coefficient", &P::thrust_coefficient, positive())
      .number("torque_coefficient", &P::torque_coefficient, positive())
      .number("rotor_inertia", &P::rotor_inertia, nonNegative());
}

ParamCheck VehicleParams::validate() const {
  ParamCheck c;
  if (name.empty()) c.fail("name", "must not be empty");
  fields().check(*this, c);
  const char* axes[3] = {"inertia.xx", "inertia.yy", "inertia.zz"};
  bool inertia_ok = true;
  for (int i = 0; i < 3; ++i) inertia_ok &= c.positive(axes[i], inertia_diag[i]);
  if (inertia_ok) {
    // Principal moments of any real body obey the triangle inequality
    // I_a + I_b >= I_c (equality only for a flat, planar body).
    for (int i = 0; i < 3; ++i) {
      const double others = inertia_diag[(i + 1) % 3] + inertia_diag[(i + 2) % 3];
      if (inertia_diag[i] > others * (1.0 + 1e-12)) {
        c.fail(axes[i], "breaks the inertia triangle inequality: must be <= " + std::to_string(others) +
                            " (sum of the other two moments), got " + std::to_string(inertia_diag[i]));
      }
    }
  }
  if (rotors.size() < 4) c.fail("rotors", "needs at least 4 rotors (got " + std::to_string(rotors.size()) + ")");
  for (size_t i = 0; i < rotors.size(); ++i) {
    const std::string f = "rotors[" + std::to_string(i) + "]";
    if (c.finite(f + ".position", rotors[i].position) && rotors[i].position.head<2>().norm() < 1e-3)
      c.fail(f + ".position", "must be at least 1 mm from the body z axis");
    if (rotors[i].spin != 1 && rotors[i].spin != -1) c.fail(f + ".spin", "must be +1 (ccw) or -1 (cw)");
  }
  // The motor is checked with its load taken from this vehicle (what the
  // simulator runs), so a stale copy in motor.load_* does not matter here.
  motorWithLoad().validate(c);
  aero.validate(c, thrust_coefficient, torque_coefficient);
  if (c.ok() && rotors.size() >= 4) {
    const double max_total = maxRotorThrust() * static_cast<double>(rotors.size());
    if (max_total <= mass * gravity)
      c.fail("motor.command_max", "maximum total thrust " + std::to_string(max_total) +
                                      " N must exceed the weight " + std::to_string(mass * gravity) + " N");
  }
  return c;
}

}  // namespace kestrel
