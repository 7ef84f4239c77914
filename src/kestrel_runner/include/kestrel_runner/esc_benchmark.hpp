// The ESC benchmark (scripts/bench key `esc`): the three ESC modes on the
// thrust stand with the vehicle's electromechanical motor and the
// blade-element/momentum rotor, per-rotor thrust step (rise time 10-90 %,
// overshoot, steady error) and the steady thrust error in a 2 and 4 m/s
// axial updraft. The ESC is identified first by the static thrust test
// (as a user would; it never reads the stand's truth); then the same runs are
// repeated with the ESC's thrust coefficient 10 % off (every mode), and the
// thrust mode once per estimator constant 10 % off, to show what calibration
// error costs each mode.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "kestrel/eval/esc_stand_test.hpp"
#include "kestrel/calibration/static_thrust_test.hpp"
#include "kestrel_config/config.hpp"
#include "kestrel_runner/progress_line.hpp"

namespace kestrel_runner {

struct EscModeFigures {
  double rise_time_s{-1.0};   // 10-90 % of the way to where the thrust settles
  double overshoot_pct{0.0};  // beyond where it settles, % of the step
  double steady_error_pct{0.0};       // zero airspeed, after the step
  double updraft_2ms_error_pct{0.0};  // hover thrust held in a 2 m/s updraft
  double updraft_4ms_error_pct{0.0};
};

struct EscBenchmarkResult {
  kestrel::StaticThrustResult identification;
  double truth_thrust_coefficient{0.0}, truth_torque_coefficient{0.0};
  double hover_thrust{0.0};  // per rotor [N], the updraft runs' setpoint
  std::vector<std::pair<std::string, EscModeFigures>> modes;            // identified ESC
  std::vector<std::pair<std::string, EscModeFigures>> thrust_coefficient_10pct_off;  // every mode
  std::vector<std::pair<std::string, EscModeFigures>> thrust_mode_constant_10pct_off;  // one constant at a time
  std::vector<std::pair<std::string, kestrel::EscStandTrace>> step_traces;           // identified ESC, per mode
};

// truth: the vehicle (its motor is run as electromechanical, axial inflow on);
// controllers: the ESC configuration before identification; progress: the
// caller's progress line (moved once per stand measurement), or none.
EscBenchmarkResult runEscBenchmark(const kestrel::VehicleParams& truth,
                                   const kestrel::ControllerConfig& controllers,
                                   const kestrel::RotorFeedbackParams& feedback, ProgressLine* progress = nullptr);

void writeEscBenchmarkJson(const std::string& path, const EscBenchmarkResult& r);
// t, then per mode: thrust setpoint, thrust, thrust estimate, speed, axial
// velocity estimate (the step runs).
void writeEscStepTracesCsv(const std::string& path, const EscBenchmarkResult& r);

}  // namespace kestrel_runner
