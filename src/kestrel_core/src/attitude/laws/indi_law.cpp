#include "kestrel/attitude/laws/indi_law.hpp"

#include "kestrel/attitude/laws/quaternion_pd_law.hpp"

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

IndiLaw::IndiLaw(const IndiParams& p, const Eigen::Matrix3d& inertia)
    : p_(p),
      inertia_(inertia),
      rate_filter_(p.filter_frequency, p.filter_damping),
      torque_filter_(p.filter_frequency, p.filter_damping) {
  retune(p);
}

void IndiLaw::retune(const IndiParams& p) {
  p_.natural_frequency = p.natural_frequency;
  p_.damping = p.damping;
  p_.max_rate = p.max_rate;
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
  const Eigen::Vector3d nu = rateLimitedPdAcceleration(kp_, kd_, p_.max_rate, q, w, ref);
  last_ = torque_filter_.value() + inertia_ * (nu - rate_filter_.rate());
  return last_;
}

}  // namespace kestrel
