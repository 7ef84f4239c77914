// Per-rotor speed-controlled ESC: thrust setpoint -> rotor speed setpoint
// through the ESC's own identified thrust coefficient, then a two-degree-of-
// freedom loop: a reference model (first-order, time_constant_up/down of the
// command map) shapes the desired speed response; feed-forward inverts the
// identified motor (first-order lag motor_time_constant, static command map)
// along it; a PI acts on the difference between the reference speed and the
// measured speed. With an exact model the PI has nothing to do during a step,
// so the step does not overshoot; it corrects what the model gets wrong.
// Conditional-integration anti-windup; the reference model is driven by the
// feed-forward after its limits, so an unreachable setpoint winds up nothing.
// Disarmed: motor stopped; armed: never below the idle command.
#pragma once
#include <Eigen/Core>

#include "kestrel/common/cached_exp.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

struct EscSpeedParams {
  double thrust_coefficient{5.7231e-6};  // identified k_F [N s^2], the ESC's own value
  MotorParams command_map;               // identified command -> speed map; its time
                                         // constants shape the reference model
  double motor_time_constant{0.02};      // identified first-order motor lag [s] (plant inversion)
  double kp{1.4};                        // [command per rad/s]
  double ki{70.0};                       // [command per rad]
  double idle_command{5.0};              // armed minimum
  void validate(ParamCheck& check) const;
  static FieldTable<EscSpeedParams> fields();  // names, limits, units (field_table.hpp)
};

struct EscOutput {
  double command{0.0};
  double speed_setpoint{0.0};
  double thrust_estimate{0.0};  // thrust mode: the estimator's thrust [N]; other modes: k_F w^2 of the measured speed
  double axial_velocity_estimate{0.0};  // thrust mode: the estimator's v_c [m/s]; 0 otherwise
  bool saturated{false};
};

class EscSpeedLoop {
 public:
  explicit EscSpeedLoop(const EscSpeedParams& p) : p_(p) {}

  // Thrust setpoint [N] -> speed setpoint sqrt(T / k_F) -> updateSpeed.
  EscOutput update(double thrust_setpoint, double measured_speed, bool armed, double dt);
  // The speed loop alone, on a speed setpoint [rad/s] (the thrust-control
  // ESC's inner loop).
  EscOutput updateSpeed(double speed_setpoint, double measured_speed, bool armed, double dt);
  const EscSpeedParams& params() const { return p_; }
  // The speed the reference model expects at the next tick [rad/s].
  double referenceSpeed() const { return reference_; }
  void reset() {
    integral_ = 0.0;
    have_reference_ = false;
  }

 private:
  EscSpeedParams p_;
  double integral_{0.0};
  double reference_{0.0};  // speed the reference model expects at this tick [rad/s]
  bool have_reference_{false};
  CachedExp reference_decay_up_, reference_decay_down_, motor_decay_;  // per-tick exp(-dt / tau)
};

}  // namespace kestrel
