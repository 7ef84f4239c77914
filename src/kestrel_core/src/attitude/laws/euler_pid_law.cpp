#include "kestrel/attitude/laws/euler_pid_law.hpp"

#include <algorithm>

#include "kestrel/common/euler_angles.hpp"

namespace kestrel {

FieldTable<EulerPidParams> EulerPidParams::fields() {
  using P = EulerPidParams;
  return FieldTable<P>()
      .vector("kp", &P::kp, between(0.0, 1e3), Need::kRequired, Axes::kRollPitchYaw)
      .vector("ki", &P::ki, between(0.0, 1e3), Need::kRequired, Axes::kRollPitchYaw)
      .vector("kd", &P::kd, between(0.0, 1e3), Need::kRequired, Axes::kRollPitchYaw)
      .vector("integral_limit", &P::integral_limit, between(0.0, 100.0), Need::kRequired, Axes::kRollPitchYaw);
}

void EulerPidParams::validate(ParamCheck& check) const { fields().check(*this, check); }

Eigen::Vector3d EulerPidLaw::compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                     const AttitudeReference& ref, double dt, const Eigen::Vector3d& unallocated) {
  const Eigen::Vector3d eta = eulerFromQuaternion(q);
  const Eigen::Vector3d eta_dot = eulerRates(eta, w);
  const EulerReference d = eulerReference(ref.attitude, ref.angular_velocity, ref.angular_acceleration);
  const Eigen::Vector3d e = eulerError(d.angle, eta);
  // [ardrone_backstepping]'s U in torque units, per axis; applied as the Euler
  // acceleration J^-1 U through the exact inverse dynamics, so at small
  // angles the torque is U itself (E = I) and at large ones the angles still
  // obey the PID's error dynamics (a torque of U about body axes would not:
  // Euler errors are not body-axis quantities away from level).
  const Eigen::Vector3d u = p_.kp.cwiseProduct(e) + p_.kd.cwiseProduct(d.rate - eta_dot) + p_.ki.cwiseProduct(integral_);
  const Eigen::Vector3d eta_ddot = u.cwiseQuotient(inertia_.diagonal()) + d.acceleration;
  for (int i = 0; i < 3; ++i) {
    // Anti-windup: an axis whose torque was cut by the mixer does not
    // integrate further in the direction of the cut.
    const bool cut = unallocated[i] != 0.0 && (unallocated[i] > 0.0) == (e[i] > 0.0);
    if (!cut) integral_[i] = std::clamp(integral_[i] + e[i] * dt, -p_.integral_limit[i], p_.integral_limit[i]);
  }
  return eulerInverseDynamics(inertia_, eta, eta_dot, w, eta_ddot);
}

}  // namespace kestrel
