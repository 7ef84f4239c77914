#include "kestrel/common/euler_angles.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

Eigen::Vector3d eulerFromQuaternion(const Eigen::Quaterniond& qin) {
  const Eigen::Quaterniond q = qin.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

Eigen::Quaterniond quaternionFromEuler(const Eigen::Vector3d& rpy) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
}

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

Eigen::Matrix3d eulerRateMatrix(const Eigen::Vector3d& e) {
  const double sr = std::sin(e.x()), cr = std::cos(e.x()), sp = std::sin(e.y()), cp = std::cos(e.y());
  Eigen::Matrix3d m;
  m << 1.0, 0.0, -sp, 0.0, cr, sr * cp, 0.0, -sr, cr * cp;
  return m;
}

Eigen::Vector3d eulerRates(const Eigen::Vector3d& e, const Eigen::Vector3d& w) {
  const double sr = std::sin(e.x()), cr = std::cos(e.x()), sp = std::sin(e.y());
  double cp = std::cos(e.y());
  if (std::abs(cp) < 0.05) cp = std::copysign(0.05, cp);  // near the gimbal lock
  const double yaw_rate = (sr * w.y() + cr * w.z()) / cp;
  return {w.x() + sp * yaw_rate, cr * w.y() - sr * w.z(), yaw_rate};
}

Eigen::Vector3d bodyAcceleration(const Eigen::Vector3d& e, const Eigen::Vector3d& ed, const Eigen::Vector3d& edd) {
  const double sr = std::sin(e.x()), cr = std::cos(e.x()), sp = std::sin(e.y()), cp = std::cos(e.y());
  Eigen::Matrix3d e_dot;  // dE/dt
  e_dot << 0.0, 0.0, -cp * ed.y(), 0.0, -sr * ed.x(), cr * cp * ed.x() - sr * sp * ed.y(), 0.0, -cr * ed.x(),
      -sr * cp * ed.x() - cr * sp * ed.y();
  return eulerRateMatrix(e) * edd + e_dot * ed;
}

}  // namespace kestrel

namespace kestrel {

Eigen::Vector3d eulerInverseDynamics(const Eigen::Matrix3d& J, const Eigen::Vector3d& e, const Eigen::Vector3d& ed,
                                     const Eigen::Vector3d& w, const Eigen::Vector3d& edd) {
  return J * bodyAcceleration(e, ed, edd) + w.cross(J * w);
}

EulerReference eulerReference(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const Eigen::Vector3d& w_dot) {
  EulerReference r;
  r.angle = eulerFromQuaternion(q);
  r.rate = eulerRates(r.angle, w);
  r.acceleration = eulerRates(r.angle, w_dot);
  return r;
}

Eigen::Vector3d eulerError(const Eigen::Vector3d& d, const Eigen::Vector3d& c) {
  return {wrapAngle(d.x() - c.x()), wrapAngle(d.y() - c.y()), wrapAngle(d.z() - c.z())};
}

}  // namespace kestrel
