#include "kestrel/sim/rotor_feedback_sensor.hpp"

namespace kestrel {

void RotorFeedbackParams::validate(ParamCheck& check) const {
  check.inRange("rotor_feedback.speed_noise_sigma", speed_noise_sigma, 0.0, 100.0);
  check.inRange("rotor_feedback.power_noise_sigma", power_noise_sigma, 0.0, 100.0);
}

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
