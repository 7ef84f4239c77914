#include "kestrel/attitude_control.hpp"

#include "kestrel/so3.hpp"

namespace kestrel {

void QuaternionAttitudeParams::validate(ParamCheck& check) const {
  const char* ax[3] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) {
    check.inRange(std::string("attitude.natural_frequency.") + ax[i], natural_frequency[i], 0.1, 200.0);
    check.inRange(std::string("attitude.damping.") + ax[i], damping[i], 0.1, 5.0);
    check.positive(std::string("attitude.max_rate.") + ax[i], max_rate[i]);
  }
}

QuaternionAttitudeController::QuaternionAttitudeController(const QuaternionAttitudeParams& p,
                                                           const Eigen::Matrix3d& inertia)
    : p_(p), inertia_(inertia) {
  kp_ = p.natural_frequency.cwiseProduct(p.natural_frequency);
  kd_ = 2.0 * p.damping.cwiseProduct(p.natural_frequency);
}

Eigen::Vector3d QuaternionAttitudeController::update(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                                     const AttitudeReference& ref) const {
  const Eigen::Vector3d e = attitudeError(q, ref.attitude);
  // Written as a rate loop: the attitude error asks for a body rate, limited
  // so that large errors (up to 180 deg) are flown at a bounded rate.
  const Eigen::Vector3d rate_ref =
      (kp_.cwiseQuotient(kd_).cwiseProduct(e) + ref.angular_velocity).cwiseMax(-p_.max_rate).cwiseMin(p_.max_rate);
  const Eigen::Vector3d alpha = kd_.cwiseProduct(rate_ref - w) + ref.angular_acceleration;
  return inertia_ * alpha + w.cross(inertia_ * w);
}

}  // namespace kestrel
