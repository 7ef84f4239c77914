#include "kestrel/sim/truth_perturbation.hpp"

namespace kestrel {

FieldTable<TruthPerturbation> TruthPerturbation::fields() {
  using P = TruthPerturbation;
  const Limit factor = between(0.2, 5.0);
  return FieldTable<P>()
      .number("mass", &P::mass, factor, Need::kOptional)
      .number("inertia", &P::inertia, factor, Need::kOptional)
      .number("thrust_coefficient", &P::thrust_coefficient, factor, Need::kOptional)
      .number("torque_coefficient", &P::torque_coefficient, factor, Need::kOptional)
      .number("rotor_inertia", &P::rotor_inertia, factor, Need::kOptional)
      .number("motor_speed_gain", &P::motor_speed_gain, factor, Need::kOptional)
      .number("motor_time_constant", &P::motor_time_constant, factor, Need::kOptional)
      .number("rotor_aerodynamics", &P::rotor_aerodynamics, factor, Need::kOptional);
}

void TruthPerturbation::validate(ParamCheck& check) const { fields().check(*this, check); }

bool TruthPerturbation::identity() const {
  return mass == 1.0 && inertia == 1.0 && thrust_coefficient == 1.0 && torque_coefficient == 1.0 &&
         rotor_inertia == 1.0 && motor_speed_gain == 1.0 && motor_time_constant == 1.0 && rotor_aerodynamics == 1.0;
}

VehicleParams perturbTruth(const VehicleParams& nominal, const TruthPerturbation& f) {
  VehicleParams t = nominal;
  t.mass *= f.mass;
  t.inertia_diag *= f.inertia;
  t.thrust_coefficient *= f.thrust_coefficient;
  t.torque_coefficient *= f.torque_coefficient;
  t.rotor_inertia *= f.rotor_inertia;
  t.motor.speed_per_command *= f.motor_speed_gain;
  t.motor.speed_at_zero_command *= f.motor_speed_gain;
  t.motor.time_constant_up *= f.motor_time_constant;
  t.motor.time_constant_down *= f.motor_time_constant;
  // No-load speed of a DC motor is V / k_e: a faster motor has a smaller k_e.
  t.motor.electromechanical.back_emf_constant /= f.motor_speed_gain;
  t.motor.electromechanical.speed_max *= f.motor_speed_gain;
  t.aero.rotor_drag.coefficient *= f.rotor_aerodynamics;
  t.aero.axial_inflow.blade_lift_constant *= f.rotor_aerodynamics;
  t.syncMotorLoad();
  return t;
}

}  // namespace kestrel
