#include "kestrel/attitude/laws/quaternion_pd_law.hpp"

#include "kestrel/common/so3.hpp"

namespace kestrel {

FieldTable<QuaternionPdParams> QuaternionPdParams::fields() {
  using P = QuaternionPdParams;
  return FieldTable<P>()
      .vector("natural_frequency", &P::natural_frequency, between(0.1, 200.0), Need::kRequired, Axes::kRollPitchYaw)
      .vector("damping", &P::damping, between(0.1, 5.0), Need::kRequired, Axes::kRollPitchYaw)
      .vector("max_rate", &P::max_rate, positive(), Need::kRequired, Axes::kRollPitchYaw);
}

void QuaternionPdParams::validate(ParamCheck& check) const { fields().check(*this, check); }

QuaternionPdLaw::QuaternionPdLaw(const QuaternionPdParams& p, const Eigen::Matrix3d& inertia) : inertia_(inertia) {
  retune(p);
}

void QuaternionPdLaw::retune(const QuaternionPdParams& p) {
  p_ = p;
  kp_ = p.natural_frequency.cwiseProduct(p.natural_frequency);
  kd_ = 2.0 * p.damping.cwiseProduct(p.natural_frequency);
}

Eigen::Vector3d rateLimitedPdAcceleration(const Eigen::Vector3d& kp, const Eigen::Vector3d& kd,
                                          const Eigen::Vector3d& max_rate, const Eigen::Quaterniond& q,
                                          const Eigen::Vector3d& w, const AttitudeReference& ref) {
  const Eigen::Vector3d e = attitudeError(q, ref.attitude);
  const Eigen::Vector3d rate_ref =
      (kp.cwiseQuotient(kd).cwiseProduct(e) + ref.angular_velocity).cwiseMax(-max_rate).cwiseMin(max_rate);
  return kd.cwiseProduct(rate_ref - w) + ref.angular_acceleration;
}

Eigen::Vector3d QuaternionPdLaw::compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                         const AttitudeReference& ref, double, const Eigen::Vector3d&) {
  const Eigen::Vector3d alpha = rateLimitedPdAcceleration(kp_, kd_, p_.max_rate, q, w, ref);
  return inertia_ * alpha + w.cross(inertia_ * w);
}

}  // namespace kestrel
