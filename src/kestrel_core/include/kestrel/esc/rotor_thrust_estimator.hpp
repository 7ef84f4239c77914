// Online thrust estimate of one rotor from its speed and electrical power,
// as [multicopter_tutorial]'s thrust-controlled ESC computes it ("C_P is measured
// electrical power ... computes C_T in real time on the electronic speed
// controller"). The rotor's aerodynamic power follows from the electrical
// power through the ESC's own motor constants,
//   i = P_e / V,  P_shaft = P_e - i^2 R,  P_aero = P_shaft - b w^2 - J_r w w_dot,
// and RotorInflowModel (with the ESC's identified constants) gives the one
// unknown that changes slowly, the axial velocity of the rotor through the
// air v_c; the thrust is then the model's thrust at the measured speed and
// that v_c, so it follows the rotor speed without lag.
//
// v_c is an observer state. Each tick the power residual
//   r = P_aero,measured - P_model(w, v_c_hat)
// is formed at the measured speed, and v_c_hat moves to drive its filtered
// value to zero: v_c_hat += dt / tau_v * H(r) / (dP/dv_c). Speed noise,
// power noise and the large J_r w w_dot term of a speed transient all pass
// the same filter H (two first-order stages); J_r w w_dot is taken as the
// exact discrete derivative of the filtered kinetic energy H(1/2 J_r w^2).
// The model is evaluated at the measured speed before filtering, so a speed
// transient with the right v_c leaves only the error of that derivative
// against the instantaneous J_r w w_dot in the power reading; since that term
// reaches 10 W in a thrust step against ~0.1 W per m/s of v_c, the observer
// holds v_c_hat while the filtered acceleration power is above a gate.
#pragma once
#include "kestrel/common/cached_exp.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/model/rotor_inflow.hpp"

namespace kestrel {

// The ESC's model of its motor, for power accounting (identified as a user
// would: supply voltage per command, winding resistance, friction, rotor inertia).
struct EscPowerModelParams {
  double volts_per_command{11.1 / 500.0};  // [V per command unit]
  double voltage_max{11.1};                // [V]
  double resistance{1.0955949304};         // R [ohm]
  double friction{1e-7};                   // b [N m s/rad]
  double rotor_inertia{1.85e-5};           // J_r [kg m^2]
  void validate(ParamCheck& check, const std::string& prefix) const;
  static FieldTable<EscPowerModelParams> fields();  // names, limits, units (field_table.hpp)
  double voltage(double command, double command_min) const;  // 0 below command_min
};

struct RotorThrustEstimatorParams {
  RotorInflowParams rotor;   // the ESC's identified rotor constants
  EscPowerModelParams motor;
  double filter_time_constant{0.01};   // each of the two stages of H [s]
  double observer_time_constant{0.2};  // tau_v: how fast v_c_hat follows the residual [s]
  double acceleration_gate{3.0};       // v_c_hat held while |H(J_r w w_dot)| exceeds this [W]
  double axial_velocity_limit{10.0};   // |v_c| bound of the inversion [m/s]
  double min_speed{100.0};             // below this speed the inflow estimate is held [rad/s]
  double min_voltage{1.0};             // below this voltage too [V]
  void validate(ParamCheck& check, const std::string& prefix) const;
  static FieldTable<RotorThrustEstimatorParams> fields();  // names, limits, units (field_table.hpp)
};

struct RotorThrustEstimate {
  double thrust{0.0};           // [N]
  double axial_velocity{0.0};   // v_c [m/s]
  double power_residual{0.0};   // filtered H(P_aero,measured - P_model) [W]
};

class RotorThrustEstimator {
 public:
  explicit RotorThrustEstimator(const RotorThrustEstimatorParams& p) : p_(p), rotor_(p.rotor) {}

  // speed [rad/s] and electrical power [W] measured at the end of a step
  // over which `voltage` [V] was applied.
  RotorThrustEstimate update(double speed, double electrical_power, double voltage, double dt);
  void reset() { started_ = false; axial_velocity_ = 0.0; }

  const RotorInflowModel& rotor() const { return rotor_; }
  const RotorThrustEstimatorParams& params() const { return p_; }

 private:
  RotorThrustEstimatorParams p_;
  RotorInflowModel rotor_;
  bool started_{false};
  double residual1_{0.0}, residual2_{0.0};  // P_shaft - b w^2 - P_model, two stages [W]
  double energy1_{0.0}, energy2_{0.0};      // 1/2 J_r w^2, two stages [J]
  double energy2_prev_{0.0};                // energy2_ one tick before the last
  double axial_velocity_{0.0};
  double residual_{0.0};
  double warmup_left_{0.0};  // [s] until the observer may move after a (re)start
  CachedExp filter_decay_;   // exp(-dt / filter_time_constant), per tick
};

}  // namespace kestrel
