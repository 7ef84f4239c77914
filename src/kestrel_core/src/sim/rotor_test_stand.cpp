#include "kestrel/sim/rotor_test_stand.hpp"

#include "kestrel/model/aerodynamics.hpp"

namespace kestrel {

RotorTestStand::RotorTestStand(const VehicleParams& truth)
    : motor_(truth.motorWithLoad()),
      rotor_(inflowParams(truth.aero.axial_inflow, truth.thrust_coefficient, truth.torque_coefficient)),
      inflow_(truth.aero.axial_inflow.enabled),
      thrust_coefficient_(truth.thrust_coefficient),
      torque_coefficient_(truth.torque_coefficient) {}

RotorAxialFlow RotorTestStand::flow(double w) const {
  if (inflow_) return rotor_.at(w, axial_velocity_);
  RotorAxialFlow f;
  f.thrust = thrust_coefficient_ * w * w;
  f.torque = torque_coefficient_ * w * w;
  f.power = f.torque * w;
  return f;
}

void RotorTestStand::reset(double speed) {
  speed_ = speed;
  power_ = 0.0;
}

void RotorTestStand::step(double command, double dt) {
  const double extra_load = flow(speed_).torque - torque_coefficient_ * speed_ * speed_;
  const MotorOutput o = motor_.advance(speed_, command, dt, extra_load);
  speed_ = o.speed;
  power_ = o.electrical_power;
}

}  // namespace kestrel
