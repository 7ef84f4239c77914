#include "kestrel/predictor/latency_estimator.hpp"

#include <cmath>

namespace kestrel {

void LatencyEstimatorParams::validate(ParamCheck& check) const {
  check.positive("latency_estimator.dt", dt);
  check.inRange("latency_estimator.window_s", window_s, dt, 60.0);
}

namespace {
// A window's samples at most: one echo per tick; motion capture at most one
// per tick on average, a few more with jitter.
size_t windowCapacity(const LatencyEstimatorParams& p) {
  return static_cast<size_t>(std::ceil(p.window_s / p.dt)) + 64;
}
}  // namespace

LatencyEstimator::LatencyEstimator(const LatencyEstimatorParams& p)
    : p_(p), flown_(windowCapacity(p)), measured_(windowCapacity(p)) {}

void LatencyEstimator::addEcho(const UplinkEcho& e) {
  if (!e.valid || !std::isfinite(e.t) || !std::isfinite(e.stamp)) return;
  const double age = e.t - e.stamp;
  if (age < -1e-9) return;  // a setpoint flown before it was issued: not an echo of this clock
  if (!flown_.empty() && e.t < flown_.back().t) return;  // out of order: not ours to reorder
  if (e.stamp == last_echo_stamp_) return;  // still flying the same setpoint: counted at its arrival
  last_echo_stamp_ = e.stamp;
  // (A tenth of a tick of slack against rounding of the times.)
  const double from = e.t - p_.window_s + 0.1 * p_.dt;
  flown_.push_back({e.t, age < 0.0 ? 0.0 : age});
  while (flown_.front().t < from) flown_.pop_front();
}

void LatencyEstimator::addMeasurement(double arrival_time, double stamp) {
  const double delay = arrival_time - stamp;
  if (!std::isfinite(delay) || delay < -1e-9) return;
  if (!measured_.empty() && arrival_time < measured_.back().t) return;
  measured_.push_back({arrival_time, delay < 0.0 ? 0.0 : delay});
  const double from = arrival_time - p_.window_s + 0.1 * p_.dt;
  while (measured_.front().t < from) measured_.pop_front();
}

namespace {
// Mean delay of a window's samples, summed afresh (a few hundred to a
// thousand): a running sum would drift by rounding over a long flight.
double meanDelay(const RingDeque<LatencyEstimator::Sample>& window) {
  double sum = 0.0;
  for (size_t i = 0; i < window.size(); ++i) sum += window[i].delay;
  return sum / static_cast<double>(window.size());
}
}  // namespace

bool LatencyEstimator::uplinkDelay(double& delay_s) const {
  if (flown_.empty()) return false;
  delay_s = meanDelay(flown_);
  return true;
}

bool LatencyEstimator::measurementDelay(double& delay_s) const {
  if (measured_.empty()) return false;
  delay_s = meanDelay(measured_);
  return true;
}

bool LatencyEstimator::estimate(double& delay_s) const {
  double up = 0.0, meas = 0.0;
  if (!uplinkDelay(up) || !measurementDelay(meas)) return false;
  delay_s = up + meas;
  return true;
}

}  // namespace kestrel
