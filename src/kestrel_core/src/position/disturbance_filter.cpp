#include "kestrel/position/disturbance_filter.hpp"

#include <algorithm>

namespace kestrel {

FieldTable<DisturbanceFilterParams> DisturbanceFilterParams::fields() {
  using P = DisturbanceFilterParams;
  return FieldTable<P>()
      .number("time_constant", &P::time_constant, between(0.0, 10.0), Need::kOptional)
      .number("rate_time_constant", &P::rate_time_constant, between(0.0, 10.0), Need::kOptional)
      .number("lead_s", &P::lead_s, between(0.0, 1.0), Need::kOptional);
}

void DisturbanceFilterParams::validate(ParamCheck& check) const { fields().check(*this, check); }

namespace {
double gainFor(double dt, double tau) { return tau > 0.0 ? std::min(1.0, dt / tau) : 1.0; }
}  // namespace

void DisturbanceFilter::update(const Eigen::Vector3d& raw, double dt) {
  const Eigen::Vector3d change = gainFor(dt, p_.time_constant) * (raw - filtered_);
  filtered_ += change;
  rate_ += gainFor(dt, p_.rate_time_constant) * (change / dt - rate_);
}

void DisturbanceFilter::reset() {
  filtered_.setZero();
  rate_.setZero();
}

}  // namespace kestrel
