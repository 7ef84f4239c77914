#include "kestrel/attitude/laws/reduced_attitude_law.hpp"

#include <cmath>

#include "kestrel/common/so3.hpp"

namespace kestrel {

FieldTable<ReducedAttitudeParams> ReducedAttitudeParams::fields() {
  using P = ReducedAttitudeParams;
  return FieldTable<P>()
      .number("tilt_time_constant", &P::tilt_time_constant, between(1e-3, 10.0))
      .number("yaw_time_constant", &P::yaw_time_constant, between(1e-3, 10.0))
      .vector("rate_time_constant", &P::rate_time_constant, between(1e-3, 10.0), Need::kRequired, Axes::kRollPitchYaw)
      .vector("max_rate", &P::max_rate, positive(), Need::kRequired, Axes::kRollPitchYaw);
}

void ReducedAttitudeParams::validate(ParamCheck& check) const { fields().check(*this, check); }

Eigen::Vector3d ReducedAttitudeLaw::compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                            const AttitudeReference& ref, double, const Eigen::Vector3d&) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const Eigen::Vector3d b3 = r.col(2);
  const Eigen::Vector3d b3_d = ref.attitude.toRotationMatrix().col(2);
  Eigen::Vector2d pq;
  const double tilt_error = std::atan2(b3.cross(b3_d).norm(), b3.dot(b3_d));
  if (r(2, 2) >= 0.5 && tilt_error <= M_PI / 3.0) {
    // [schoellig2021]: first-order shaping of R13, R23 through the kinematics.
    const double r13_dot = (b3_d.x() - b3.x()) / p_.tilt_time_constant;
    const double r23_dot = (b3_d.y() - b3.y()) / p_.tilt_time_constant;
    Eigen::Matrix2d m;
    m << r(1, 0), -r(0, 0), r(1, 1), -r(0, 1);
    pq = m * Eigen::Vector2d(r13_dot, r23_dot) / r(2, 2);
  } else {
    // Great circle from b3 to b3_d, in body axes (the body z component of
    // b3 x b3_d is zero: b3 is body z).
    const Eigen::Vector3d axis_world = b3.cross(b3_d);
    const double n = axis_world.norm();
    Eigen::Vector3d axis_body = n > 1e-9 ? Eigen::Vector3d(r.transpose() * axis_world / n) : Eigen::Vector3d::UnitX();
    pq = axis_body.head<2>() * (tilt_error / p_.tilt_time_constant);
  }
  const double yaw_error = attitudeError(q, ref.attitude).z();
  Eigen::Vector3d rate(pq.x(), pq.y(), yaw_error / p_.yaw_time_constant);
  rate = (rate + ref.angular_velocity).cwiseMax(-p_.max_rate).cwiseMin(p_.max_rate);
  rate_sp_ = rate;
  return inertia_ * ((rate - w).cwiseQuotient(p_.rate_time_constant) + ref.angular_acceleration) + w.cross(inertia_ * w);
}

}  // namespace kestrel
