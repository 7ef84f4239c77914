#include "kestrel/attitude/laws/indi_law.hpp"

#include "kestrel/common/so3.hpp"

namespace kestrel {

FieldTable<IndiParams> IndiParams::fields() {
  using P = IndiParams;
  return FieldTable<P>()
      .vector("natural_frequency", &P::natural_frequency, between(0.1, 200.0), Need::kRequired, Axes::kRollPitchYaw)
      .vector("damping", &P::damping, between(0.1, 5.0), Need::kRequired, Axes::kRollPitchYaw)
      .vector("max_rate", &P::max_rate, positive(), Need::kRequired, Axes::kRollPitchYaw)
      // Up to 400 rad/s: the exact discretisation holds at any rate, but
      // beyond about a fifth of the 1 kHz tick's Nyquist the filter no longer
      // filters the gyro noise it differentiates.
      .number("filter_frequency", &P::filter_frequency, between(5.0, 400.0))
      .number("filter_damping", &P::filter_damping, between(0.3, 2.0), Need::kOptional)
      .choice("actuator", &P::actuator, kIndiActuatorNames, Need::kOptional)
      .number("actuator_time_constant", &P::actuator_time_constant, between(0.001, 0.5), Need::kOptional)
      .choice("thrust_increment", &P::thrust_increment, kIndiThrustIncrementNames, Need::kOptional);
}

void IndiParams::validate(ParamCheck& check) const { fields().check(*this, check); }

void SecondOrderLowPass3::reset(const Eigen::Vector3d& value) {
  x_ = value;
  v_.setZero();
}

// Phi = exp(A dt), Gamma = A^-1 (Phi - I) B for A = [0 1; -wf^2 -2 zeta wf],
// B = [0; wf^2]: a Taylor series of exp (|A dt| < 1 within the limits, 24
// terms reach machine precision), A invertible (det = wf^2 > 0).
void SecondOrderLowPass3::discretise(double dt) {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -wf_ * wf_, -2.0 * zeta_ * wf_;
  const Eigen::Matrix2d ad = a * dt;
  Eigen::Matrix2d term = Eigen::Matrix2d::Identity(), sum = Eigen::Matrix2d::Identity();
  for (int k = 1; k < 24; ++k) {
    term = (term * ad) / static_cast<double>(k);
    sum += term;
  }
  phi_ = sum;
  gamma_ = a.inverse() * (phi_ - Eigen::Matrix2d::Identity()) * Eigen::Vector2d(0.0, wf_ * wf_);
  dt_ = dt;
}

void SecondOrderLowPass3::update(const Eigen::Vector3d& u, double dt) {
  if (dt != dt_) discretise(dt);
  const Eigen::Vector3d x = phi_(0, 0) * x_ + phi_(0, 1) * v_ + gamma_(0) * u;
  v_ = phi_(1, 0) * x_ + phi_(1, 1) * v_ + gamma_(1) * u;
  x_ = x;
}

IndiLaw::IndiLaw(const IndiParams& p, const Eigen::Matrix3d& inertia)
    : p_(p),
      inertia_(inertia),
      rate_filter_(p.filter_frequency, p.filter_damping),
      torque_filter_(p.filter_frequency, p.filter_damping) {
  kp_ = p.natural_frequency.cwiseProduct(p.natural_frequency);
  kd_ = 2.0 * p.damping.cwiseProduct(p.natural_frequency);
}

Eigen::Vector3d IndiLaw::compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                                 double dt, const Eigen::Vector3d&) {
  const Eigen::Vector3d* given = achievedTorque();
  const Eigen::Vector3d achieved = given ? *given : last_;
  if (!started_) {  // a clean start: at rest in the filters, at the present rate and torque
    rate_filter_.reset(w);
    torque_filter_.reset(achieved);
    started_ = true;
  }
  rate_filter_.update(w, dt);
  torque_filter_.update(achieved, dt);
  const Eigen::Vector3d e = attitudeError(q, ref.attitude);
  const Eigen::Vector3d rate_ref =
      (kp_.cwiseQuotient(kd_).cwiseProduct(e) + ref.angular_velocity).cwiseMax(-p_.max_rate).cwiseMin(p_.max_rate);
  const Eigen::Vector3d nu = kd_.cwiseProduct(rate_ref - w) + ref.angular_acceleration;
  last_ = torque_filter_.value() + inertia_ * (nu - rate_filter_.rate());
  return last_;
}

}  // namespace kestrel
