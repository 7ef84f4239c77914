#include "kestrel/predictor/latency_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

void LatencyEstimatorParams::validate(ParamCheck& check) const {
  check.inRange("latency_estimator.max_delay_s", max_delay_s, 0.001, 2.0);
  check.inRange("latency_estimator.resolution_s", resolution_s, response.dt, max_delay_s);
  check.positive("latency_estimator.highpass_time_constant_s", highpass_time_constant_s);
  check.positive("latency_estimator.averaging_time_s", averaging_time_s);
  check.inRange("latency_estimator.min_contrast", min_contrast, 0.0, 1.0);
  response.validate(check, "latency_estimator");
}

LatencyEstimator::LatencyEstimator(const LatencyEstimatorParams& p)
    : p_(p),
      candidates_(static_cast<int>(std::lround(p.max_delay_s / p.resolution_s)) + 1),
      response_(p.response) {
  // History: the longest candidate plus two measurement intervals of slack.
  const size_t n = static_cast<size_t>(std::lround(p.max_delay_s / p.response.dt)) + 200;
  velocity_.assign(n, Eigen::Vector2d::Zero());
  s_mc_.assign(candidates_, 0.0);
  s_cc_.assign(candidates_, 0.0);
  cost_.assign(candidates_, 0.0);
}

void LatencyEstimator::setCommand(double thrust, const Eigen::Quaterniond& attitude,
                                  const Eigen::Vector3d& angular_velocity) {
  const ResponseCommand c = response_.command(thrust, attitude, angular_velocity);
  // A non-finite attitude keeps the last good one.
  command_.thrust = c.thrust;
  if (attitude.coeffs().allFinite() && attitude.norm() > 0.5) command_.target = c.target;
  if (!has_command_) state_.attitude = command_.target;
  has_command_ = true;
}

void LatencyEstimator::tick(double t) {
  // The predictor's response model, without the delay.
  const Eigen::Vector3d a = response_.step(state_, &command_);
  v_model_ += a.head<2>() * p_.response.dt;
  t_ = t;
  // Kept high-passed (the same two stages as the measurement's): the filter
  // is linear and time-invariant, so the high-passed velocity delayed by a
  // candidate is the delayed high-passed velocity, one filter for all.
  velocity_[head_] = hp_model_.apply(v_model_, p_.response.dt, p_.highpass_time_constant_s);
  head_ = (head_ + 1) % velocity_.size();
  filled_ = std::min(filled_ + 1, velocity_.size());
}

Eigen::Vector2d LatencyEstimator::modelledVelocityAt(double t) const {
  // Ticks are evenly spaced: index from the newest, linear interpolation.
  const double back = (t_ - t) / p_.response.dt;
  const double max_back = static_cast<double>(filled_) - 1.0;
  const double b = std::clamp(back, 0.0, max_back);
  const size_t i0 = static_cast<size_t>(std::floor(b));
  const double f = b - static_cast<double>(i0);
  const size_t n = velocity_.size();
  const size_t newest = (head_ + n - 1) % n;
  const Eigen::Vector2d& v0 = velocity_[(newest + n - i0) % n];
  const Eigen::Vector2d& v1 = velocity_[(newest + n - std::min(i0 + 1, static_cast<size_t>(max_back))) % n];
  return (1.0 - f) * v0 + f * v1;
}

// Two first-order high-pass stages, each tau s / (tau s + 1) discretised by
// the bilinear (Tustin) map: y = a y_prev + b (x - x_prev), a = (2 tau - T) /
// (2 tau + T), b = 2 tau / (2 tau + T). Unlike the backward difference it
// adds no half-sample delay, so the measurement's filter (T = the 5 ms
// motion-capture interval) and the model's (T = one tick) have the same
// phase to O((w T)^2): a difference there would read as latency.
Eigen::Vector2d LatencyEstimator::HighPass::apply(const Eigen::Vector2d& x, double T, double tau) {
  const double a = (2.0 * tau - T) / (2.0 * tau + T), b = 2.0 * tau / (2.0 * tau + T);
  const Eigen::Vector2d y1 = a * out1 + b * (x - in);
  const Eigen::Vector2d y2 = a * out2 + b * (y1 - out1);
  in = x;
  out1 = y1;
  out2 = y2;
  return y2;
}

void LatencyEstimator::addMeasurement(double arrival_time, double stamp, const Eigen::Vector3d& position) {
  if (!position.allFinite() || !std::isfinite(stamp) || !std::isfinite(arrival_time)) return;
  // The measurement delay is read off the time stamps (its mean, with the
  // same forgetting as the cost): a jittery link then neither corrupts the
  // measured velocity nor, arriving out of order, breaks its sequence.
  const double delay = arrival_time - stamp;
  const double since = measurement_delay_count_ == 0 ? 0.0 : std::max(0.0, arrival_time - last_arrival_);
  measurement_delay_ = measurement_delay_count_ == 0
                           ? delay
                           : measurement_delay_ + (delay - measurement_delay_) * std::min(1.0, since / p_.averaging_time_s);
  ++measurement_delay_count_;
  last_arrival_ = arrival_time;
  if (!have_last_ || stamp <= last_stamp_) {
    if (!have_last_) {
      have_last_ = true;
      last_stamp_ = stamp;
      last_position_ = position;
    }
    return;  // older than the newest one used: its velocity is not formed
  }
  const double interval = stamp - last_stamp_;
  const Eigen::Vector2d v_meas = (position - last_position_).head<2>() / interval;
  // The velocity is that of the midpoint of the two samples' time stamps,
  // seen at the command-side clock after the mean measurement delay.
  const double mid = 0.5 * (stamp + last_stamp_) + measurement_delay_;
  last_stamp_ = stamp;
  last_position_ = position;
  // Not before the model has the history every candidate needs.
  if (!has_command_ || static_cast<double>(filled_) * p_.response.dt < p_.max_delay_s + interval + 0.01) return;
  const double forget = std::exp(-interval / p_.averaging_time_s);
  weight_ = forget * weight_ + 1.0;
  const Eigen::Vector2d m = hp_meas_.apply(v_meas, interval, p_.highpass_time_constant_s);
  s_mm_ = forget * s_mm_ + m.squaredNorm();
  const double step = p_.resolution_s / p_.response.dt;
  const long ticks_per_candidate = std::lround(step);
  const double back = (t_ - mid) / p_.response.dt;
  const long span = static_cast<long>(std::floor(back)) + (candidates_ - 1) * ticks_per_candidate + 1;
  if (std::abs(step - static_cast<double>(ticks_per_candidate)) < 1e-9 && back >= 0.0 &&
      span < static_cast<long>(filled_)) {
    // Candidates a whole number of ticks apart: the same interpolation
    // weight for all, walking back through the ring buffer.
    const size_t n = velocity_.size();
    const long i0 = static_cast<long>(std::floor(back));
    const double f = back - static_cast<double>(i0);
    size_t at = (head_ + n - 1 - static_cast<size_t>(i0) % n) % n;  // the sample i0 ticks before the newest
    const size_t stride = static_cast<size_t>(ticks_per_candidate) % n;
    for (int c = 0; c < candidates_; ++c) {
      const size_t before = at == 0 ? n - 1 : at - 1;
      const Eigen::Vector2d v = (1.0 - f) * velocity_[at] + f * velocity_[before];
      s_mc_[c] = forget * s_mc_[c] + m.dot(v);
      s_cc_[c] = forget * s_cc_[c] + v.squaredNorm();
      at = at >= stride ? at - stride : at + n - stride;
    }
  } else {
    for (int c = 0; c < candidates_; ++c) {
      const Eigen::Vector2d v = modelledVelocityAt(mid - c * p_.resolution_s);
      s_mc_[c] = forget * s_mc_[c] + m.dot(v);
      s_cc_[c] = forget * s_cc_[c] + v.squaredNorm();
    }
  }
  ++used_;
}

bool LatencyEstimator::estimate(double& delay_s) const {
  // A few high-pass time constants of data first (the filters' start-up).
  if (weight_ <= 0.0 || used_ < 50) return false;
  // The residual after the best gain per candidate, S_mm - S_mc^2 / S_cc.
  for (int c = 0; c < candidates_; ++c) cost_[c] = s_cc_[c] > 0.0 ? s_mm_ - s_mc_[c] * s_mc_[c] / s_cc_[c] : s_mm_;
  const auto it = std::min_element(cost_.begin(), cost_.end());
  const int i = static_cast<int>(it - cost_.begin());
  double mean = 0.0;
  for (double c : cost_) mean += c;
  mean /= static_cast<double>(cost_.size());
  if (!(mean > 0.0) || (mean - *it) / mean < p_.min_contrast) return false;
  double offset = 0.0;
  if (i > 0 && i + 1 < candidates_) {
    const double cm = cost_[i - 1], c0 = cost_[i], cp = cost_[i + 1];
    const double den = cm - 2.0 * c0 + cp;
    if (den > 0.0) offset = std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5);
  }
  delay_s = (static_cast<double>(i) + offset) * p_.resolution_s;
  return true;
}

}  // namespace kestrel
