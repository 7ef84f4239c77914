#include "kestrel/eval/esc_stand_test.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

void EscStandTrace::clear() {
  for (auto* v : {&t, &thrust_setpoint, &thrust, &thrust_estimate, &axial_velocity_estimate, &speed, &command}) v->clear();
}

namespace {
EscBankParams bankFor(EscMode mode) {
  EscBankParams b;
  b.mode = mode;
  return b;
}
}  // namespace

EscStandTest::EscStandTest(const VehicleParams& truth, const EscSpeedParams& speed, const EscThrustParams& thrust,
                           EscMode mode, const RotorFeedbackParams& feedback, double dt)
    : stand_(truth),
      esc_(speed, thrust, bankFor(mode), 1, dt),
      sensor_(feedback),
      speed_(Eigen::VectorXd::Zero(1)),
      power_(Eigen::VectorXd::Zero(1)),
      speed_meas_(Eigen::VectorXd::Zero(1)),
      power_meas_(Eigen::VectorXd::Zero(1)),
      dt_(dt) {
  sp_.armed = true;
  sp_.thrust = Eigen::VectorXd::Zero(1);
}

void EscStandTest::run(double thrust_setpoint, double seconds) {
  const long n = std::lround(seconds / dt_);
  sp_.thrust[0] = thrust_setpoint;
  for (long k = 0; k < n; ++k) {
    speed_[0] = stand_.speed();
    power_[0] = stand_.electricalPower();
    sensor_.measure(speed_, power_, speed_meas_, power_meas_);
    const double cmd = esc_.update(sp_, speed_meas_, 0.0, &power_meas_)[0];
    stand_.step(cmd, dt_);
    t_ += dt_;
    trace_.t.push_back(t_);
    trace_.thrust_setpoint.push_back(thrust_setpoint);
    trace_.thrust.push_back(stand_.thrust());
    trace_.thrust_estimate.push_back(esc_.outputs()[0].thrust_estimate);
    trace_.axial_velocity_estimate.push_back(esc_.outputs()[0].axial_velocity_estimate);
    trace_.speed.push_back(stand_.speed());
    trace_.command.push_back(cmd);
  }
}

ScalarStepResponse analyseScalarStep(const std::vector<double>& t, const std::vector<double>& y, double t0,
                                     double from, double to) {
  ScalarStepResponse r;
  const double span = to - from;
  if (span == 0.0) return r;
  double t10 = -1.0, t90 = -1.0;
  for (size_t k = 0; k < t.size() && k < y.size(); ++k) {
    if (t[k] < t0) continue;
    const double f = (y[k] - from) / span;  // fraction of the step done
    if (t10 < 0.0 && f >= 0.1) t10 = t[k];
    if (t90 < 0.0 && f >= 0.9) t90 = t[k];
    r.overshoot = std::max(r.overshoot, f - 1.0);
  }
  if (t10 >= 0.0 && t90 >= 0.0) r.rise_time = t90 - t10;
  return r;
}

double meanOver(const std::vector<double>& t, const std::vector<double>& y, double t_begin, double t_end) {
  double sum = 0.0;
  long n = 0;
  for (size_t k = 0; k < t.size() && k < y.size(); ++k) {
    if (t[k] < t_begin || t[k] > t_end) continue;
    sum += y[k];
    ++n;
  }
  return n ? sum / static_cast<double>(n) : std::nan("");
}

}  // namespace kestrel
