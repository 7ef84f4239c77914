// Trajectory-tracking figures over the ticks a trajectory is flown (seed
// 001's table 4.1): max |e| per axis, max |e_yaw|, RMS of |e|; and, for a
// disturbance at event_time (a wind step), how long after it the error took
// to come back and stay within recovery_band on every axis.
#pragma once
#include <Eigen/Core>

namespace kestrel {

struct TrackingSummary {
  double start{-1.0};                                   // first tracked tick [s]
  double duration{0.0};                                 // tracked time [s]
  Eigen::Vector3d max_axis{Eigen::Vector3d::Zero()};    // [m]
  double max_yaw_deg{0.0};
  double rmse{0.0};                                     // [m]
  double recovery_time{-1.0};  // [s] after event_time; 0: never left the band; -1: no event or not back
  Eigen::Vector3d max_axis_after_event{Eigen::Vector3d::Zero()};
};

class TrackingMetrics {
 public:
  explicit TrackingMetrics(double event_time = -1.0, double recovery_band = 0.01)
      : event_(event_time), band_(recovery_band) {}
  void add(double t, double dt, const Eigen::Vector3d& position, const Eigen::Vector3d& reference, double yaw,
           double reference_yaw);
  TrackingSummary summary() const;

 private:
  double event_, band_;
  double duration_{0.0}, sq_{0.0}, yaw_max_{0.0};
  Eigen::Vector3d max_{Eigen::Vector3d::Zero()}, max_after_{Eigen::Vector3d::Zero()};
  double last_outside_after_event_{-1.0};
  bool saw_after_event_{false};
  double last_t_{0.0};
  double first_t_{-1.0};
};

}  // namespace kestrel
