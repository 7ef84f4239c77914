#include "kestrel/attitude/laws/backstepping_law.hpp"

#include "kestrel/common/euler_angles.hpp"

namespace kestrel {

FieldTable<BacksteppingParams> BacksteppingParams::fields() {
  using P = BacksteppingParams;
  return FieldTable<P>()
      .vector("c_angle", &P::c_angle, between(1e-3, 1e3), Need::kRequired, Axes::kRollPitchYaw)
      .vector("c_rate", &P::c_rate, between(1e-3, 1e3), Need::kRequired, Axes::kRollPitchYaw);
}

void BacksteppingParams::validate(ParamCheck& check) const { fields().check(*this, check); }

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
