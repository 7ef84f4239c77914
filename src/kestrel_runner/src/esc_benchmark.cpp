#include "kestrel_runner/esc_benchmark.hpp"

#include "kestrel_runner/bench_io.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace kestrel_runner {
namespace {

using kestrel::EscMode;

constexpr double kStepFrom = 0.6, kStepTo = 0.9;  // [N] per rotor
constexpr double kDt = 1e-3;
constexpr double kMeasureS = 2.0 + 2.0 + 3.0 + 3.0;  // the sim time of one measure(): the step, the two updrafts

double pct(double measured, double target) { return 100.0 * std::abs(measured / target - 1.0); }

EscModeFigures measure(const kestrel::VehicleParams& truth, const kestrel::EscSpeedParams& speed,
                       const kestrel::EscThrustParams& thrust, EscMode mode,
                       const kestrel::RotorFeedbackParams& feedback, double hover_thrust,
                       kestrel::EscStandTrace* step_trace) {
  EscModeFigures f;
  {
    kestrel::EscStandTest s(truth, speed, thrust, mode, feedback, kDt);
    s.run(kStepFrom, 2.0);
    const double t0 = s.time(), start = s.stand().thrust();
    s.run(kStepTo, 2.0);
    const kestrel::EscStandTrace& tr = s.trace();
    // Rise and overshoot against where the thrust settles (a miscalibrated
    // ESC settles off the setpoint), steady error against the setpoint.
    const double settled = kestrel::meanOver(tr.t, tr.thrust, t0 + 1.5, t0 + 2.0);
    const kestrel::ScalarStepResponse st = kestrel::analyseScalarStep(tr.t, tr.thrust, t0, start, settled);
    f.rise_time_s = st.rise_time;
    f.overshoot_pct = 100.0 * st.overshoot;
    f.steady_error_pct = pct(settled, kStepTo);
    if (step_trace) *step_trace = tr;
  }
  for (const double updraft : {2.0, 4.0}) {
    kestrel::EscStandTest s(truth, speed, thrust, mode, feedback, kDt);
    s.setAxialVelocity(-updraft);
    s.run(hover_thrust, 3.0);
    const kestrel::EscStandTrace& tr = s.trace();
    const double e = pct(kestrel::meanOver(tr.t, tr.thrust, 2.0, 3.0), hover_thrust);
    (updraft == 2.0 ? f.updraft_2ms_error_pct : f.updraft_4ms_error_pct) = e;
  }
  return f;
}

}  // namespace

EscBenchmarkResult runEscBenchmark(const kestrel::VehicleParams& vehicle,
                                   const kestrel::ControllerConfig& controllers,
                                   const kestrel::RotorFeedbackParams& feedback, ProgressLine* progress) {
  if (!controllers.esc_thrust_model)
    throw std::invalid_argument("esc benchmark: the controllers file has no esc.thrust_model");
  kestrel::VehicleParams truth = vehicle;
  truth.motor.type = kestrel::MotorType::kElectromechanical;
  truth.aero.axial_inflow.enabled = true;
  truth.syncMotorLoad();
  const kestrel::ParamCheck check = truth.validate();
  if (!check.ok()) throw std::invalid_argument("esc benchmark: vehicle: " + check.summary());

  EscBenchmarkResult r;
  r.truth_thrust_coefficient = truth.thrust_coefficient;
  r.truth_torque_coefficient = truth.torque_coefficient;
  r.hover_thrust = truth.mass * truth.gravity / static_cast<double>(truth.rotorCount());
  kestrel::EscSpeedParams speed = controllers.esc;
  kestrel::EscThrustParams thrust = controllers.esc_thrust;
  r.identification = kestrel::runStaticThrustTest(truth, thrust.estimator.motor, feedback, {});
  kestrel::applyStaticThrustResult(r.identification, speed, thrust);

  const std::vector<std::pair<std::string, EscMode>> modes = {
      {"open_loop", EscMode::kOpenLoop}, {"speed", EscMode::kSpeed}, {"thrust", EscMode::kThrust}};
  // The thrust mode with one estimator constant 10 % high at a time.
  const std::vector<std::pair<std::string, double kestrel::RotorInflowParams::*>> constants = {
      {"thrust_coefficient", &kestrel::RotorInflowParams::thrust_coefficient},
      {"torque_coefficient", &kestrel::RotorInflowParams::torque_coefficient},
      {"air_density", &kestrel::RotorInflowParams::air_density},
      {"blade_lift_constant", &kestrel::RotorInflowParams::blade_lift_constant},
      {"induced_power_factor", &kestrel::RotorInflowParams::induced_power_factor}};
  // The measurements below: each mode, each mode with k_F off, the thrust mode with each constant off.
  int measured = 0;
  const int measurements = static_cast<int>(2 * modes.size() + constants.size());
  if (progress) {
    progress->label("ESC stand tests");
    progress->beginRun(kMeasureS * measurements);
  }
  const auto next = [&] {
    if (progress) progress->show(kMeasureS * measured++);
  };
  for (const auto& [name, mode] : modes) {
    kestrel::EscStandTrace trace;
    next();
    r.modes.emplace_back(name, measure(truth, speed, thrust, mode, feedback, r.hover_thrust, &trace));
    r.step_traces.emplace_back(name, std::move(trace));
  }
  // k_F 10 % high: every mode converts thrust with it.
  kestrel::EscSpeedParams speed_off = speed;
  kestrel::EscThrustParams thrust_off = thrust;
  speed_off.thrust_coefficient *= 1.1;
  thrust_off.estimator.rotor.thrust_coefficient *= 1.1;
  for (const auto& [name, mode] : modes) {
    next();
    r.thrust_coefficient_10pct_off.emplace_back(
        name, measure(truth, speed_off, thrust_off, mode, feedback, r.hover_thrust, nullptr));
  }
  for (const auto& [name, member] : constants) {
    kestrel::EscThrustParams t = thrust;
    t.estimator.rotor.*member *= 1.1;
    kestrel::EscSpeedParams s = speed;
    if (member == &kestrel::RotorInflowParams::thrust_coefficient) s.thrust_coefficient *= 1.1;
    next();
    r.thrust_mode_constant_10pct_off.emplace_back(
        name, measure(truth, s, t, EscMode::kThrust, feedback, r.hover_thrust, nullptr));
  }
  if (progress) progress->clear();
  return r;
}

namespace {

Json figuresJson(const EscModeFigures& f) {
  auto num = [](double v) {
    return !std::isfinite(v) || v < -0.5 ? Json(nullptr) : Json(v);  // rise time -1: never reached
  };
  return {{"rise_time_s", num(f.rise_time_s)},
          {"overshoot_pct", num(f.overshoot_pct)},
          {"steady_error_pct", num(f.steady_error_pct)},
          {"updraft_2ms_error_pct", num(f.updraft_2ms_error_pct)},
          {"updraft_4ms_error_pct", num(f.updraft_4ms_error_pct)}};
}

Json tableJson(const std::vector<std::pair<std::string, EscModeFigures>>& rows) {
  Json t = Json::object();
  for (const auto& [name, f] : rows) t[name] = figuresJson(f);
  return t;
}

}  // namespace

void writeEscBenchmarkJson(const std::string& path, const EscBenchmarkResult& r) {
  const kestrel::StaticThrustResult& id = r.identification;
  Json j;
  j["identification"] = {{"thrust_coefficient", finiteOrNull(id.thrust_coefficient)},
                         {"truth_thrust_coefficient", finiteOrNull(r.truth_thrust_coefficient)},
                         {"torque_coefficient", finiteOrNull(id.torque_coefficient)},
                         {"truth_torque_coefficient", finiteOrNull(r.truth_torque_coefficient)},
                         {"speed_per_command", finiteOrNull(id.speed_per_command)},
                         {"speed_at_zero_command", finiteOrNull(id.speed_at_zero_command)},
                         {"motor_time_constant_s", finiteOrNull(id.motor_time_constant)},
                         {"points", id.points}};
  j["hover_thrust_n"] = finiteOrNull(r.hover_thrust);
  j["step_n"] = {kStepFrom, kStepTo};
  for (const auto& [name, f] : r.modes) j[name] = figuresJson(f);
  j["thrust_coefficient_10pct_off"] = tableJson(r.thrust_coefficient_10pct_off);
  j["thrust_mode_constant_10pct_off"] = tableJson(r.thrust_mode_constant_10pct_off);
  writeJsonFile(path, j);
}

void writeEscStepTracesCsv(const std::string& path, const EscBenchmarkResult& r) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  o << "t";
  for (const auto& [name, tr] : r.step_traces)
    o << "," << name << "_setpoint," << name << "_thrust," << name << "_estimate," << name << "_speed," << name
      << "_axial_velocity_estimate";
  o << "\n" << std::setprecision(7);
  const size_t n = r.step_traces.empty() ? 0 : r.step_traces.front().second.t.size();
  for (size_t k = 0; k < n; ++k) {
    o << r.step_traces.front().second.t[k];
    for (const auto& [name, tr] : r.step_traces)
      o << "," << tr.thrust_setpoint[k] << "," << tr.thrust[k] << "," << tr.thrust_estimate[k] << "," << tr.speed[k] << ","
        << tr.axial_velocity_estimate[k];
    o << "\n";
  }
}

}  // namespace kestrel_runner
