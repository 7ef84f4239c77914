#include "kestrel/sim/rotor_feedback_sensor.hpp"

namespace kestrel {

FieldTable<RotorFeedbackParams> RotorFeedbackParams::fields() {
  using P = RotorFeedbackParams;
  return FieldTable<P>()
      .flag("enabled", &P::enabled)
      .number("speed_noise_sigma", &P::speed_noise_sigma, between(0.0, 100.0), Need::kOptional)
      .number("power_noise_sigma", &P::power_noise_sigma, between(0.0, 100.0), Need::kOptional)
      .seed("seed", &P::seed);
}

void RotorFeedbackParams::validate(ParamCheck& check) const { fields().check(*this, check); }

RotorFeedbackSensor::RotorFeedbackSensor(const RotorFeedbackParams& p) : p_(p), rng_(p.seed) {}

void RotorFeedbackSensor::measure(const Eigen::VectorXd& speed, const Eigen::VectorXd& power,
                                  Eigen::VectorXd& speed_out, Eigen::VectorXd& power_out) {
  speed_out = speed;  // same size: no allocation; aliasing is harmless (element copy)
  power_out = power;
  if (!p_.enabled) return;
  if (p_.speed_noise_sigma > 0.0)
    for (Eigen::Index i = 0; i < speed_out.size(); ++i) speed_out[i] += p_.speed_noise_sigma * rng_.gaussian();
  if (p_.power_noise_sigma > 0.0)
    for (Eigen::Index i = 0; i < power_out.size(); ++i) power_out[i] += p_.power_noise_sigma * rng_.gaussian();
}

}  // namespace kestrel
