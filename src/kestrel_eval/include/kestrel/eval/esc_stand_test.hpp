// An ESC bank of one rotor driving a RotorTestStand at the loop rate, with the
// rotor feedback (speed, electrical power) through the vehicle's sensor
// model: the harness of the ESC unit tests and of the `esc` benchmark.
// Records per tick the thrust setpoint, the load cell's thrust, the ESC's
// thrust estimate, the rotor speed and the command.
#pragma once
#include <vector>

#include "kestrel/esc/esc_bank.hpp"
#include "kestrel/sim/rotor_feedback_sensor.hpp"
#include "kestrel/sim/rotor_test_stand.hpp"

namespace kestrel {

struct EscStandTrace {
  std::vector<double> t, thrust_setpoint, thrust, thrust_estimate, axial_velocity_estimate, speed, command;
  void clear();
};

class EscStandTest {
 public:
  EscStandTest(const VehicleParams& truth, const EscSpeedParams& speed, const EscThrustParams& thrust, EscMode mode,
               const RotorFeedbackParams& feedback, double dt);

  void setAxialVelocity(double v) { stand_.setAxialVelocity(v); }
  // Runs `seconds` with a constant thrust setpoint (armed), appending to the trace.
  void run(double thrust_setpoint, double seconds);
  const EscStandTrace& trace() const { return trace_; }
  EscStandTrace& trace() { return trace_; }
  const RotorTestStand& stand() const { return stand_; }
  double time() const { return t_; }

 private:
  RotorTestStand stand_;
  EscBank esc_;
  RotorFeedbackSensor sensor_;
  RotorThrustSetpoint sp_;
  Eigen::VectorXd speed_, power_, speed_meas_, power_meas_;
  EscStandTrace trace_;
  double dt_;
  double t_{0.0};
};

// Step figures of a scalar response y(t) from `from` to `to` starting at t0.
struct ScalarStepResponse {
  double rise_time{-1.0};  // 10 % to 90 % of the step [s]; -1: never reached
  double overshoot{0.0};   // beyond `to`, fraction of |to - from|
};
ScalarStepResponse analyseScalarStep(const std::vector<double>& t, const std::vector<double>& y, double t0,
                                     double from, double to);

// Mean of y over the samples with t in [t_begin, t_end].
double meanOver(const std::vector<double>& t, const std::vector<double>& y, double t_begin, double t_end);

}  // namespace kestrel
