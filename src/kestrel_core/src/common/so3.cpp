#include "kestrel/common/so3.hpp"

#include <cmath>

namespace kestrel {

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

Eigen::Quaterniond attitudeFromThrustAndYaw(const Eigen::Vector3d& thrust_dir, double yaw) {
  const Eigen::Vector3d z = thrust_dir.normalized();
  // x = y_c x z with y_c the heading's left vector: the projection of body x
  // on the horizontal plane then points exactly along the heading, so yawOf()
  // returns the requested yaw whatever the tilt (Mellinger & Kumar 2011).
  const Eigen::Vector3d y_c(-std::sin(yaw), std::cos(yaw), 0.0);
  Eigen::Vector3d x = y_c.cross(z);
  if (x.norm() < 1e-6) x = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);  // thrust horizontal along y_c
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return Eigen::Quaterniond(R).normalized();
}

Eigen::Quaterniond attitudeOfThrustVector(const Eigen::Vector3d& thrust_vector, double yaw) {
  const double norm = thrust_vector.norm();
  return norm > 1e-9 && thrust_vector.allFinite() ? attitudeFromThrustAndYaw(thrust_vector / norm, yaw)
                                                  : Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

Eigen::Vector3d attitudeError(const Eigen::Quaterniond& current, const Eigen::Quaterniond& desired) {
  Eigen::Quaterniond e = current.conjugate() * desired;
  if (e.w() < 0.0) e.coeffs() = -e.coeffs();
  const double s = e.vec().norm();
  if (s < 1e-12) return 2.0 * e.vec();
  const double angle = 2.0 * std::atan2(s, e.w());
  return e.vec() * (angle / s);
}

Eigen::Quaterniond quaternionExp(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

}  // namespace kestrel
