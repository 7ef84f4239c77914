#include "kestrel/position/disturbance_filter.hpp"

#include <algorithm>

namespace kestrel {

void DisturbanceFilterParams::validate(ParamCheck& check) const {
  check.inRange("position.disturbance_time_constant", time_constant, 0.0, 10.0);
  check.inRange("position.disturbance_rate_time_constant", rate_time_constant, 0.0, 10.0);
  check.inRange("position.disturbance_lead_s", lead_s, 0.0, 1.0);
}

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
