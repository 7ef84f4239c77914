#include "kestrel/sim/motion_capture.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "kestrel/common/so3.hpp"

namespace kestrel {

void MotionCaptureParams::validate(ParamCheck& check, double dt) const {
  check.inRange("mocap.rate_hz", rate_hz, 1.0, 1.0 / dt);
  check.inRange("mocap.delay_s", delay_s, 0.0, 1.0);
  check.inRange("mocap.delay_jitter_s", delay_jitter_s, 0.0, 1.0);
  check.inRange("mocap.position_noise_sigma", position_noise_sigma, 0.0, 0.1);
  check.inRange("mocap.attitude_noise_sigma", attitude_noise_sigma, 0.0, 0.2);
}

MotionCaptureSensor::MotionCaptureSensor(const MotionCaptureParams& p, double dt)
    : dt_(dt),
      period_ticks_(std::max<int64_t>(1, std::llround(1.0 / (p.rate_hz * dt)))),
      delay_ticks_(std::llround(p.delay_s / dt)),
      position_sigma_(p.position_noise_sigma),
      attitude_sigma_(p.attitude_noise_sigma),
      rng_(p.seed),
      jitter_ticks_(std::llround(p.delay_jitter_s / dt)),
      jitter_rng_(p.jitter_seed) {}

std::optional<PoseMeasurement> MotionCaptureSensor::update(int64_t tick, const RigidBodyState& truth) {
  if (tick % period_ticks_ == 0) {
    PoseMeasurement m;
    m.stamp = static_cast<double>(tick) * dt_;
    m.position = truth.position;
    m.attitude = truth.attitude;
    if (position_sigma_ > 0.0) m.position += position_sigma_ * rng_.gaussian3();
    if (attitude_sigma_ > 0.0)
      m.attitude = (truth.attitude * quaternionExp(attitude_sigma_ * rng_.gaussian3())).normalized();
    int64_t release = tick + delay_ticks_;
    if (jitter_ticks_ > 0)
      release += std::min(jitter_ticks_, static_cast<int64_t>(jitter_rng_.uniform() * static_cast<double>(jitter_ticks_ + 1)));
    auto it = pending_.end();
    while (it != pending_.begin() && std::prev(it)->first > release) --it;
    pending_.insert(it, {release, m});
  }
  if (!pending_.empty() && pending_.front().first <= tick) {
    PoseMeasurement m = pending_.front().second;
    pending_.pop_front();
    return m;
  }
  return std::nullopt;
}

}  // namespace kestrel
