#include "kestrel/sim/motion_capture.hpp"

#include <algorithm>
#include <cmath>

#include "kestrel/common/so3.hpp"

namespace kestrel {

FieldTable<MotionCaptureParams> MotionCaptureParams::fields() {
  using P = MotionCaptureParams;
  return FieldTable<P>()
      .number("rate_hz", &P::rate_hz, between(1.0, 1e5))
      .number("delay_s", &P::delay_s, between(0.0, 1.0))
      .number("delay_jitter_s", &P::delay_jitter_s, between(0.0, 1.0), Need::kOptional)
      .number("position_noise_sigma", &P::position_noise_sigma, between(0.0, 0.1), Need::kOptional)
      .number("attitude_noise_sigma_deg", &P::attitude_noise_sigma, between(0.0, 11.4), Need::kOptional, kDegrees)
      .seed("seed", &P::seed)
      .seed("jitter_seed", &P::jitter_seed);
}

void MotionCaptureParams::validate(ParamCheck& check, double dt) const {
  fields().check(*this, check);
  if (rate_hz > 1.0 / dt) check.inRange("rate_hz", rate_hz, 1.0, 1.0 / dt);  // at most one sample a tick
}

MotionCaptureSensor::MotionCaptureSensor(const MotionCaptureParams& p, double dt)
    : dt_(dt),
      period_ticks_(std::max<int64_t>(1, std::llround(1.0 / (p.rate_hz * dt)))),
      delay_ticks_(std::llround(p.delay_s / dt)),
      position_sigma_(p.position_noise_sigma),
      attitude_sigma_(p.attitude_noise_sigma),
      rng_(p.seed),
      jitter_ticks_(std::llround(p.delay_jitter_s / dt)),
      jitter_rng_(p.jitter_seed),
      pending_(static_cast<size_t>((delay_ticks_ + jitter_ticks_) / period_ticks_ + 2)) {}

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
    size_t at = pending_.size();
    while (at > 0 && pending_[at - 1].first > release) --at;
    pending_.insert(at, {release, m});
  }
  if (!pending_.empty() && pending_.front().first <= tick) {
    PoseMeasurement m = pending_.front().second;
    pending_.pop_front();
    return m;
  }
  return std::nullopt;
}

}  // namespace kestrel
