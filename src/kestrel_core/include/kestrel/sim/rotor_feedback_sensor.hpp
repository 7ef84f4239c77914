// Rotor feedback as the ESCs report it: per-rotor speed and electrical power
// with additive white Gaussian noise, independent per rotor and per sample.
// Not modelled: speed quantisation (commutation-period measurement), power
// sensor offset, filtering; readings are not clamped, so a stopped rotor can
// read a small negative speed or power.
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/random.hpp"

namespace kestrel {

struct RotorFeedbackParams {
  bool enabled{false};
  double speed_noise_sigma{2.0};  // [rad/s], in [0, 100]
  double power_noise_sigma{0.1};  // [W], in [0, 100]
  uint64_t seed{4};
  void validate(ParamCheck& check) const;
  static FieldTable<RotorFeedbackParams> fields();  // names, limits, units (field_table.hpp)
};

class RotorFeedbackSensor {
 public:
  explicit RotorFeedbackSensor(const RotorFeedbackParams& p);

  // speed_out = speed + noise, power_out = power + noise (resized to the
  // inputs' sizes; no allocation once the sizes match; the outputs may alias
  // the inputs). Disabled: exact copies. Random numbers per call: one per
  // rotor for the speeds, then one per rotor for the powers (none for a
  // quantity whose sigma is zero).
  void measure(const Eigen::VectorXd& speed, const Eigen::VectorXd& power, Eigen::VectorXd& speed_out,
               Eigen::VectorXd& power_out);

  const RotorFeedbackParams& params() const { return p_; }

 private:
  RotorFeedbackParams p_;
  GaussianSource rng_;
};

}  // namespace kestrel
