// The simulator's truth as the nominal vehicle times configured factors, so
// that controllers, ESCs and the predictor (which read the nominal file) face
// the model mismatch a real vehicle has. Factor 1 everywhere: truth = nominal.
#pragma once
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

struct TruthPerturbation {
  double mass{1.0};
  double inertia{1.0};              // all three principal moments
  double thrust_coefficient{1.0};   // k_F
  double torque_coefficient{1.0};   // k_M
  double rotor_inertia{1.0};        // J_r
  double motor_speed_gain{1.0};     // command map slope and offset; electromechanical 1 / k_e
  double motor_time_constant{1.0};  // first-order lags
  double rotor_aerodynamics{1.0};   // rotor drag and axial inflow coefficients
  void validate(ParamCheck& check) const;
  static FieldTable<TruthPerturbation> fields();  // names, limits, units (field_table.hpp)
  bool identity() const;
};

VehicleParams perturbTruth(const VehicleParams& nominal, const TruthPerturbation& f);

}  // namespace kestrel
