// Per-tick accumulation of the figures a run is judged by: position error
// against the reference (RMSE and maximum, per axis and overall), attitude
// error against the commanded attitude, settling after the last reference
// step, control effort and saturation count. Only armed ticks count.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel {

struct FlightMetricsSummary {
  double duration{0.0};              // armed time [s]
  Eigen::Vector3d rmse_axis{Eigen::Vector3d::Zero()};  // [m]
  Eigen::Vector3d max_axis{Eigen::Vector3d::Zero()};   // max |e| per axis [m]
  double rmse{0.0};                  // RMS of |e| [m]
  double max_error{0.0};             // max |e| [m]
  double attitude_rmse_deg{0.0};     // true vs commanded attitude
  double attitude_max_deg{0.0};
  double settling_time{-1.0};        // [s] after the last reference step into the band; -1: not settled
  double control_effort{0.0};        // RMS of per-rotor thrust setpoint minus hover share [N]
  long saturation_ticks{0};          // ticks where the mixer could not allocate the demand
};

class FlightMetrics {
 public:
  // settling_band [m]; a reference jump larger than step_threshold [m] in
  // one tick counts as a step.
  explicit FlightMetrics(double settling_band = 0.05, double step_threshold = 0.01)
      : band_(settling_band), step_threshold_(step_threshold) {}

  void add(double t, double dt, bool armed, const Eigen::Vector3d& position, const Eigen::Vector3d& reference,
           const Eigen::Quaterniond& attitude, const Eigen::Quaterniond& commanded_attitude,
           const Eigen::VectorXd& rotor_thrust_setpoint, double hover_thrust_per_rotor, bool saturated);

  FlightMetricsSummary summary() const;

 private:
  double band_;
  double step_threshold_;
  double duration_{0.0};
  Eigen::Vector3d sq_axis_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d max_axis_{Eigen::Vector3d::Zero()};
  double sq_{0.0};
  double max_{0.0};
  double att_sq_{0.0};
  double att_max_{0.0};
  double effort_sq_{0.0};
  long effort_samples_{0};
  long saturation_{0};
  bool have_ref_{false};
  Eigen::Vector3d last_ref_{Eigen::Vector3d::Zero()};
  double step_time_{0.0};
  double last_outside_{-1.0};
  bool last_inside_{false};
};

}  // namespace kestrel
