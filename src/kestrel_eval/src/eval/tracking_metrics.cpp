#include "kestrel/eval/tracking_metrics.hpp"

#include <cmath>

#include "kestrel/common/euler_angles.hpp"

namespace kestrel {

void TrackingMetrics::add(double t, double dt, const Eigen::Vector3d& p, const Eigen::Vector3d& ref, double yaw,
                          double ref_yaw) {
  const Eigen::Vector3d e = (p - ref).cwiseAbs();
  max_ = max_.cwiseMax(e);
  yaw_max_ = std::max(yaw_max_, std::abs(wrapAngle(yaw - ref_yaw)) * 180.0 / M_PI);
  sq_ += e.squaredNorm() * dt;
  duration_ += dt;
  last_t_ = t;
  if (first_t_ < 0.0) first_t_ = t;
  if (event_ >= 0.0 && t >= event_) {
    saw_after_event_ = true;
    max_after_ = max_after_.cwiseMax(e);
    if (e.maxCoeff() > band_) last_outside_after_event_ = t;
  }
}

TrackingSummary TrackingMetrics::summary() const {
  TrackingSummary s;
  s.start = first_t_;
  s.duration = duration_;
  s.max_axis = max_;
  s.max_yaw_deg = yaw_max_;
  s.rmse = duration_ > 0.0 ? std::sqrt(sq_ / duration_) : 0.0;
  s.max_axis_after_event = max_after_;
  if (saw_after_event_) {
    if (last_outside_after_event_ < 0.0) s.recovery_time = 0.0;
    else if (last_outside_after_event_ < last_t_ - 1e-9) s.recovery_time = last_outside_after_event_ - event_;
  }
  return s;
}

}  // namespace kestrel
