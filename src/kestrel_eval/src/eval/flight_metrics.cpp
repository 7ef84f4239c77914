#include "kestrel/eval/flight_metrics.hpp"

#include <cmath>

namespace kestrel {

void FlightMetrics::add(double t, double dt, bool armed, const Eigen::Vector3d& p, const Eigen::Vector3d& ref,
                        const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_cmd, const Eigen::VectorXd& thrust_sp,
                        double hover_share, bool saturated) {
  if (!armed) return;
  if (!have_ref_ || (ref - last_ref_).norm() > step_threshold_) {
    step_time_ = t;
    last_outside_ = t;
    have_ref_ = true;
  }
  last_ref_ = ref;
  const Eigen::Vector3d e = p - ref;
  const double en = e.norm();
  duration_ += dt;
  sq_axis_ += e.cwiseAbs2() * dt;
  max_axis_ = max_axis_.cwiseMax(e.cwiseAbs());
  sq_ += en * en * dt;
  max_ = std::max(max_, en);
  const double att = Eigen::AngleAxisd(q.conjugate() * q_cmd).angle();
  const double att_short = std::min(att, 2.0 * M_PI - att) * 180.0 / M_PI;
  att_sq_ += att_short * att_short * dt;
  att_max_ = std::max(att_max_, att_short);
  for (Eigen::Index i = 0; i < thrust_sp.size(); ++i) {
    const double d = thrust_sp[i] - hover_share;
    effort_sq_ += d * d;
    ++effort_samples_;
  }
  if (saturated) ++saturation_;
  if (en > band_) last_outside_ = t;
  last_inside_ = en <= band_;
}

FlightMetricsSummary FlightMetrics::summary() const {
  FlightMetricsSummary s;
  s.duration = duration_;
  if (duration_ <= 0.0) return s;
  s.rmse_axis = (sq_axis_ / duration_).cwiseSqrt();
  s.max_axis = max_axis_;
  s.rmse = std::sqrt(sq_ / duration_);
  s.max_error = max_;
  s.attitude_rmse_deg = std::sqrt(att_sq_ / duration_);
  s.attitude_max_deg = att_max_;
  s.settling_time = last_inside_ ? last_outside_ - step_time_ : -1.0;
  s.control_effort = effort_samples_ ? std::sqrt(effort_sq_ / static_cast<double>(effort_samples_)) : 0.0;
  s.saturation_ticks = saturation_;
  return s;
}

}  // namespace kestrel
