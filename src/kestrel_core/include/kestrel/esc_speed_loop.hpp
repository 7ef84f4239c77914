// Per-rotor speed-controlled ESC: thrust setpoint -> rotor speed setpoint
// through the ESC's own identified thrust coefficient, then a two-degree-of-
// freedom loop: feed-forward from the identified command map, and a PI on the
// difference between the speed a reference model (the identified first-order
// motor lag, time_constant_up of the command map) expects and the measured
// speed. With an exact model the PI has nothing to do during a step, so the
// step does not overshoot; it corrects what the model gets wrong.
// Conditional-integration anti-windup; the reference model is driven by the
// feed-forward after its limits, so an unreachable setpoint winds up nothing.
// Disarmed: motor stopped; armed: never below the idle command.
#pragma once
#include <Eigen/Core>

#include "kestrel/param_check.hpp"
#include "kestrel/vehicle_params.hpp"

namespace kestrel {

struct EscSpeedParams {
  double thrust_coefficient{5.7231e-6};  // identified k_F [N s^2], the ESC's own value
  MotorParams command_map;               // identified command -> speed map
  double kp{1.4};                        // [command per rad/s]
  double ki{70.0};                       // [command per rad]
  double idle_command{5.0};              // armed minimum
  void validate(ParamCheck& check) const;
};

struct EscOutput {
  double command{0.0};
  double speed_setpoint{0.0};
  bool saturated{false};
};

class EscSpeedLoop {
 public:
  explicit EscSpeedLoop(const EscSpeedParams& p) : p_(p) {}

  EscOutput update(double thrust_setpoint, double measured_speed, bool armed, double dt);
  void reset() {
    integral_ = 0.0;
    have_reference_ = false;
  }

 private:
  EscSpeedParams p_;
  double integral_{0.0};
  double reference_{0.0};  // speed the reference model expects at this tick [rad/s]
  bool have_reference_{false};
};

}  // namespace kestrel
