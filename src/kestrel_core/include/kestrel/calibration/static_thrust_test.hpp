// Identification of a rotor's static coefficients as a user does it: the
// motor on a thrust stand at zero airspeed, held at a series of constant
// commands; at each one, after it settles, the load cell's thrust, the ESC's
// speed reading and the electrical power are averaged. Least squares through
// the origin then gives
//   k_F = sum T w^2 / sum w^4,   k_M = sum P_a w^3 / sum w^6,
// and a straight line w = s n + w_0 through the (command, speed) points: the
// ESC's static command map ([ardrone_backstepping] eq. 3 is such a fit), and the motor's
// first-order lag from the speed step into the point nearest hover (area method),
// with the aerodynamic power P_a = P_e - (P_e / V)^2 R - b w^2 from the
// user's own motor measurements (EscPowerModelParams). The stand knows the
// truth; the fit only sees the noisy readings.
#pragma once
#include <cstdint>
#include <vector>

#include "kestrel/esc/esc_thrust_loop.hpp"
#include "kestrel/sim/rotor_feedback_sensor.hpp"
#include "kestrel/esc/rotor_thrust_estimator.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

struct StaticThrustTestParams {
  std::vector<double> commands{150, 200, 250, 300, 350, 400, 450, 500};
  double settle_s{1.0};                 // per point, before averaging
  double average_s{2.0};                // per point
  double load_cell_noise_sigma{0.005};  // [N] per 1 kHz sample
  double hover_command{350.0};          // the lag is measured on the step into the point nearest this
  uint64_t seed{11};
  double dt{1e-3};
};

struct StaticThrustResult {
  double thrust_coefficient{0.0};   // k_F [N s^2]
  double torque_coefficient{0.0};   // k_M [N m s^2]
  double thrust_fit_rms{0.0};       // residual of T = k_F w^2, fraction of the mean thrust
  double power_fit_rms{0.0};        // residual of P_a = k_M w^3, fraction of the mean power
  double speed_per_command{0.0};    // s of the command map [rad/s per unit]
  double speed_at_zero_command{0.0};  // w_0 [rad/s]
  double motor_time_constant{0.0};    // first-order lag of the speed step into the point nearest hover_command [s]
  int points{0};
};

// The ESC takes what the test identified: k_F (every mode), k_M (thrust
// mode), the command map and the motor lag (speed loop feed-forward).
void applyStaticThrustResult(const StaticThrustResult& r, EscSpeedParams& speed, EscThrustParams& thrust);

StaticThrustResult runStaticThrustTest(const VehicleParams& truth, const EscPowerModelParams& motor,
                                       const RotorFeedbackParams& feedback, const StaticThrustTestParams& p);

// The ESC as the user's static thrust test identifies it on this vehicle (the
// truth, as built): k_F, k_M, command map and motor lag written into `speed`
// and `thrust`. The test reads the electrical power, so it needs the
// electromechanical motor and the thrust model's motor constants; what
// stops it, or an impossible result, is reported in `check`.
void calibrateEscOnStand(const VehicleParams& truth, const RotorFeedbackParams& feedback, bool has_thrust_model,
                         EscSpeedParams& speed, EscThrustParams& thrust, ParamCheck& check);

}  // namespace kestrel
