#include "kestrel/attitude_estimator.hpp"

#include <cmath>

#include "kestrel/so3.hpp"

namespace kestrel {

void ComplementaryFilterParams::validate(ParamCheck& check) const {
  check.nonNegative("estimator.k_p", k_p);
  check.nonNegative("estimator.k_i", k_i);
  check.inRange("estimator.accel_gate", accel_gate, 0.0, 1.0);
  check.positive("estimator.gravity", gravity);
}

void ComplementaryFilter::update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& a, double dt, double initial_yaw) {
  if (!initialised_) {
    const Eigen::Vector3d up_body = a.norm() > 1e-6 ? a.normalized() : Eigen::Vector3d::UnitZ();
    // Level attitude: body z maps to world up; then apply the initial heading.
    const Eigen::Quaterniond tilt = Eigen::Quaterniond::FromTwoVectors(up_body, Eigen::Vector3d::UnitZ());
    reset(Eigen::Quaterniond(Eigen::AngleAxisd(initial_yaw, Eigen::Vector3d::UnitZ())) * tilt);
  }
  Eigen::Vector3d w_mes = Eigen::Vector3d::Zero();
  const double norm = a.norm();
  if (norm > 1e-6 && std::abs(norm / p_.gravity - 1.0) < p_.accel_gate) {
    const Eigen::Vector3d v_meas = a / norm;
    const Eigen::Vector3d v_est = q_.conjugate() * Eigen::Vector3d::UnitZ();
    w_mes = v_meas.cross(v_est);
  }
  bias_ -= p_.k_i * w_mes * dt;
  const Eigen::Vector3d w = gyro - bias_ + p_.k_p * w_mes;
  q_ = (q_ * quaternionExp(w * dt)).normalized();
}

}  // namespace kestrel
