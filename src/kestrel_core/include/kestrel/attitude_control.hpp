// Quaternion attitude controller: proportional on the short-way rotation
// error, derivative on the body-rate error, plus the gyroscopic term so the
// closed loop is a decoupled second-order system per axis:
//   tau = J (Kp e_R + Kd (w_d - w) + w_dot_d) + w x J w
// with Kp = wn^2, Kd = 2 zeta wn per axis (seed 000's second-order tuning).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kestrel/param_check.hpp"

namespace kestrel {

struct QuaternionAttitudeParams {
  Eigen::Vector3d natural_frequency{18.0, 18.0, 6.0};  // [rad/s] roll, pitch, yaw
  Eigen::Vector3d damping{0.8, 0.8, 0.9};
  Eigen::Vector3d max_rate{6.0, 6.0, 3.0};             // body-rate reference clamp [rad/s]
  void validate(ParamCheck& check) const;
};

struct AttitudeReference {
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};      // feed-forward, body [rad/s]
  Eigen::Vector3d angular_acceleration{Eigen::Vector3d::Zero()};  // feed-forward, body [rad/s^2]
};

class QuaternionAttitudeController {
 public:
  QuaternionAttitudeController(const QuaternionAttitudeParams& p, const Eigen::Matrix3d& inertia);

  // Returns the body torque [N m].
  Eigen::Vector3d update(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& angular_velocity,
                         const AttitudeReference& ref) const;

 private:
  QuaternionAttitudeParams p_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d kp_;
  Eigen::Vector3d kd_;
};

}  // namespace kestrel
