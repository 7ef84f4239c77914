// Onboard attitude estimate from the IMU: the passive complementary filter
// on SO(3) with gyro-bias estimation (seed 004, after Mahony et al.):
//   q_dot = 1/2 q (x) (gyro - b + k_P w_mes),  b_dot = -k_I w_mes,
//   w_mes = v_meas x v_est, v = gravity direction from the accelerometer.
// The accelerometer is trusted only while its norm is close to g.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kestrel/param_check.hpp"

namespace kestrel {

struct ComplementaryFilterParams {
  double k_p{0.2};            // attitude correction gain [rad/s]
  double k_i{0.0};            // bias gain [rad/s^2]; 0 disables bias estimation
  double accel_gate{0.15};    // use accel only when | |a|/g - 1 | < gate
  double gravity{9.81};
  void validate(ParamCheck& check) const;
};

class ComplementaryFilter {
 public:
  explicit ComplementaryFilter(const ComplementaryFilterParams& p) : p_(p) {}

  void reset(const Eigen::Quaterniond& q) { q_ = q.normalized(); bias_.setZero(); initialised_ = true; }
  // One IMU sample. Before the first reset, the filter levels itself from the
  // accelerometer with the given initial yaw.
  void update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force, double dt, double initial_yaw = 0.0);

  const Eigen::Quaterniond& attitude() const { return q_; }
  const Eigen::Vector3d& gyroBias() const { return bias_; }
  Eigen::Vector3d angularVelocity(const Eigen::Vector3d& gyro) const { return gyro - bias_; }
  bool initialised() const { return initialised_; }

 private:
  ComplementaryFilterParams p_;
  Eigen::Quaterniond q_{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d bias_{Eigen::Vector3d::Zero()};
  bool initialised_{false};
};

}  // namespace kestrel
