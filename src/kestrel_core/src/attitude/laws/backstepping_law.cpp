#include "kestrel/attitude/laws/backstepping_law.hpp"

#include "kestrel/common/euler_angles.hpp"

namespace kestrel {

void BacksteppingParams::validate(ParamCheck& check) const {
  const char* ax[3] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) {
    check.inRange(std::string("attitude.backstepping.c_angle.") + ax[i], c_angle[i], 1e-3, 1e3);
    check.inRange(std::string("attitude.backstepping.c_rate.") + ax[i], c_rate[i], 1e-3, 1e3);
  }
}

Eigen::Vector3d BacksteppingLaw::compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                         const AttitudeReference& ref, double, const Eigen::Vector3d&) {
  const Eigen::Vector3d x1 = eulerFromQuaternion(q);
  const Eigen::Vector3d x2 = eulerRates(x1, w);
  const EulerReference d = eulerReference(ref.attitude, ref.angular_velocity, ref.angular_acceleration);
  const Eigen::Vector3d z1 = eulerError(d.angle, x1);
  const Eigen::Vector3d z1_dot = d.rate - x2;
  const Eigen::Vector3d z2 = x2 - d.rate - p_.c_angle.cwiseProduct(z1);
  const Eigen::Vector3d x2_dot = d.acceleration + p_.c_angle.cwiseProduct(z1_dot) + z1 - p_.c_rate.cwiseProduct(z2);
  return eulerInverseDynamics(inertia_, x1, x2, w, x2_dot);
}

}  // namespace kestrel
