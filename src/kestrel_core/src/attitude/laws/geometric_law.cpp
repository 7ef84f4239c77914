#include "kestrel/attitude/laws/geometric_law.hpp"

namespace kestrel {

FieldTable<GeometricParams> GeometricParams::fields() {
  using P = GeometricParams;
  return FieldTable<P>()
      .vector("natural_frequency", &P::natural_frequency, between(0.1, 200.0), Need::kRequired, Axes::kRollPitchYaw)
      .vector("damping", &P::damping, between(0.1, 5.0), Need::kRequired, Axes::kRollPitchYaw);
}

void GeometricParams::validate(ParamCheck& check) const { fields().check(*this, check); }

GeometricLaw::GeometricLaw(const GeometricParams& p, const Eigen::Matrix3d& inertia) : inertia_(inertia) { retune(p); }

void GeometricLaw::retune(const GeometricParams& p) {
  const Eigen::Matrix3d& inertia = inertia_;
  const Eigen::Vector3d j = inertia.diagonal();
  kp_ = j.cwiseProduct(p.natural_frequency.cwiseProduct(p.natural_frequency));
  kd_ = j.cwiseProduct(2.0 * p.damping.cwiseProduct(p.natural_frequency));
}

Eigen::Vector3d GeometricLaw::compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                      const AttitudeReference& ref, double, const Eigen::Vector3d&) {
  const Eigen::Matrix3d rt = ref.attitude.toRotationMatrix().transpose() * q.toRotationMatrix();  // R~
  const Eigen::Matrix3d skew = rt - rt.transpose();
  const Eigen::Vector3d vrp(skew(2, 1), skew(0, 2), skew(1, 0));
  const Eigen::Vector3d w_star = rt.transpose() * ref.angular_velocity;  // W* in the current body frame
  const Eigen::Vector3d w_err = w - w_star;
  const Eigen::Vector3d u2 = -0.5 * kp_.cwiseProduct(vrp) - kd_.cwiseProduct(w_err);
  const Eigen::Vector3d feed_forward =
      inertia_ * (rt.transpose() * ref.angular_acceleration - w.cross(w_star)) + w.cross(inertia_ * w);
  return feed_forward + u2;
}

}  // namespace kestrel
