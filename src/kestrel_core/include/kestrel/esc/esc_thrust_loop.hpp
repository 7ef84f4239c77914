// Per-rotor thrust-controlled ESC ([multicopter_tutorial], "Motor-Rotor control loop
// design on ESC"): an outer PI on the thrust that RotorThrustEstimator
// computes online from rotor speed and electrical power, around the
// two-degree-of-freedom speed loop of EscSpeedLoop. The speed setpoint is
//   w_sp = w_ff(T_sp, v_c_hat) + kp e + ki int(e),  e = T_sp - T_hat,
// where w_ff inverts the ESC's rotor model at the estimated axial velocity,
// so a change of inflow (an updraft) moves the speed setpoint as soon as
// the estimator sees it, and the integral removes what the inversion leaves.
//
// [multicopter_tutorial]'s inner loops (current "tuned nearly unstable", then mechanical
// power) are folded into the speed loop here: the simulated motor has no
// winding inductance (current follows the voltage within the tick), and at a
// known inflow the rotor's speed fixes its power. The anti-windup stops the
// thrust integral while the speed loop is saturated in the same direction.
#pragma once
#include "kestrel/common/field_table.hpp"
#include "kestrel/esc/esc_speed_loop.hpp"
#include "kestrel/esc/rotor_thrust_estimator.hpp"

namespace kestrel {

struct EscThrustParams {
  RotorThrustEstimatorParams estimator;
  double kp{0.0};     // [rad/s per N]
  double ki{1000.0};  // [rad/s per N s]
  void validate(ParamCheck& check) const;  // fields "thrust_model.*"
  static FieldTable<EscThrustParams> fields();  // the thrust_model block
};

class EscThrustLoop {
 public:
  EscThrustLoop(const EscSpeedParams& speed, const EscThrustParams& thrust)
      : p_(thrust), speed_(speed), estimator_(thrust.estimator) {}

  // measured_power: electrical power of the step that just ended [W].
  EscOutput update(double thrust_setpoint, double measured_speed, double measured_power, bool armed, double dt);
  void reset();

 private:
  EscThrustParams p_;
  EscSpeedLoop speed_;
  RotorThrustEstimator estimator_;
  RotorThrustEstimate last_;
  double integral_{0.0};      // [N s]
  double last_command_{0.0};  // command applied over the step being measured
};

}  // namespace kestrel
