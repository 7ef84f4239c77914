#include "kestrel/sim/wind.hpp"

#include <cmath>

namespace kestrel {

namespace {
const char* const kAxis[3] = {"x", "y", "z"};
}

FieldTable<WindParams::Turbulence> WindParams::turbulenceFields() {
  using P = WindParams::Turbulence;
  return FieldTable<P>()
      .flag("enabled", &P::enabled)
      .vector("sigma", &P::sigma, between(0.0, 20.0), Need::kOptional)
      .vector("length_scale", &P::length_scale, between(0.01, 1.0e4), Need::kOptional)
      .number("airspeed", &P::airspeed, between(0.01, 100.0), Need::kOptional);
}

FieldTable<WindParams> WindParams::fields() {
  using P = WindParams;
  return FieldTable<P>()
      .vector("constant", &P::constant, between(-50.0, 50.0), Need::kOptional)
      .vector("step", &P::step, between(-50.0, 50.0), Need::kOptional)
      .number("step_time_s", &P::step_time, finiteOnly(), Need::kOptional)
      .seed("seed", &P::seed);
}

void WindParams::validate(ParamCheck& check) const {
  fields().check(*this, check);
  ParamCheck t("turbulence");
  turbulenceFields().check(turbulence, t);
  check.merge(t);
}

WindModel::WindModel(const WindParams& p, double dt) : p_(p), dt_(dt), rng_(p.seed) {
  if (!p_.turbulence.enabled) return;
  for (int i = 0; i < 3; ++i) {
    const double x = p_.turbulence.airspeed * dt_ / p_.turbulence.length_scale[i];
    a_[i] = std::exp(-x);
    drive_[i] = p_.turbulence.sigma[i] * std::sqrt(-std::expm1(-2.0 * x));  // 1 - a^2 without cancellation
  }
  const Eigen::Vector3d n = rng_.gaussian3();
  turbulence_ = p_.turbulence.sigma.cwiseProduct(n);  // stationary start
}

Eigen::Vector3d WindModel::update(double t) {
  if (p_.turbulence.enabled) {
    if (started_) {
      const Eigen::Vector3d n = rng_.gaussian3();
      turbulence_ = a_.cwiseProduct(turbulence_) + drive_.cwiseProduct(n);
    }
    started_ = true;
  }
  Eigen::Vector3d w = p_.constant;
  if (p_.step_time >= 0.0 && t >= p_.step_time - 1e-9) w += p_.step;
  if (p_.turbulence.enabled) w += turbulence_;
  return w;
}

}  // namespace kestrel
