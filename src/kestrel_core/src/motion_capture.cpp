#include "kestrel/motion_capture.hpp"

#include <cmath>

namespace kestrel {

void MotionCaptureParams::validate(ParamCheck& check, double dt) const {
  check.inRange("mocap.rate_hz", rate_hz, 1.0, 1.0 / dt);
  check.inRange("mocap.delay_s", delay_s, 0.0, 1.0);
}

MotionCaptureSensor::MotionCaptureSensor(const MotionCaptureParams& p, double dt)
    : dt_(dt),
      period_ticks_(std::max<int64_t>(1, std::llround(1.0 / (p.rate_hz * dt)))),
      delay_ticks_(std::llround(p.delay_s / dt)) {}

std::optional<PoseMeasurement> MotionCaptureSensor::update(int64_t tick, const RigidBodyState& truth) {
  if (tick % period_ticks_ == 0) {
    PoseMeasurement m;
    m.stamp = static_cast<double>(tick) * dt_;
    m.position = truth.position;
    m.attitude = truth.attitude;
    pending_.emplace_back(tick + delay_ticks_, m);
  }
  if (!pending_.empty() && pending_.front().first <= tick) {
    PoseMeasurement m = pending_.front().second;
    pending_.pop_front();
    return m;
  }
  return std::nullopt;
}

}  // namespace kestrel
