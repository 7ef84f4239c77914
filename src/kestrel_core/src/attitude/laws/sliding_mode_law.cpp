#include "kestrel/attitude/laws/sliding_mode_law.hpp"

#include <algorithm>
#include <cmath>

#include "kestrel/common/euler_angles.hpp"

namespace kestrel {

FieldTable<SlidingModeParams> SlidingModeParams::fields() {
  using P = SlidingModeParams;
  return FieldTable<P>()
      .vector("lambda", &P::lambda, between(1e-3, 1e3), Need::kRequired, Axes::kRollPitchYaw)
      .vector("gain", &P::gain, between(0.0, 1e4), Need::kRequired, Axes::kRollPitchYaw)
      .vector("boundary_layer", &P::boundary_layer, between(0.0, 100.0), Need::kRequired, Axes::kRollPitchYaw);
}

void SlidingModeParams::validate(ParamCheck& check) const { fields().check(*this, check); }

Eigen::Vector3d SlidingModeLaw::compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                        const AttitudeReference& ref, double, const Eigen::Vector3d&) {
  const Eigen::Vector3d eta = eulerFromQuaternion(q);
  const Eigen::Vector3d eta_dot = eulerRates(eta, w);
  const EulerReference c = eulerReference(ref.attitude, ref.angular_velocity, ref.angular_acceleration);
  const Eigen::Vector3d e = -eulerError(c.angle, eta);  // eta - eta_c, wrapped
  const Eigen::Vector3d e_dot = eta_dot - c.rate;
  const Eigen::Vector3d s = e_dot + p_.lambda.cwiseProduct(e);
  Eigen::Vector3d sw;
  for (int i = 0; i < 3; ++i) {
    const double phi = p_.boundary_layer[i];
    sw[i] = phi > 0.0 ? std::clamp(s[i] / phi, -1.0, 1.0) : (s[i] > 0.0 ? 1.0 : (s[i] < 0.0 ? -1.0 : 0.0));
  }
  const Eigen::Vector3d eta_ddot = c.acceleration - p_.lambda.cwiseProduct(e_dot) - p_.gain.cwiseProduct(sw);
  return eulerInverseDynamics(inertia_, eta, eta_dot, w, eta_ddot);
}

}  // namespace kestrel
