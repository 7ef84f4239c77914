// Motion-capture pose sensor: samples the true pose at a fixed rate and
// releases each sample a fixed delay later, all in simulation ticks so that
// the same run always sees the same measurements.
//
// Noise ([multicopter_tutorial]: xi_meas = xi + eta): when a sample is taken, the position
// gets independent N(0, position_noise_sigma^2) per world axis and the
// attitude a small random body-frame rotation, q_meas = q_true * exp(eta) with
// eta ~ N(0, attitude_noise_sigma^2 I3) (so attitudeError(q_true, q_meas) =
// eta); the delay line then carries the noisy sample. Samples are independent
// (no marker-geometry or correlated errors, no dropouts). Zero sigma: the
// true pose exactly, and no random number is drawn for that part.
//
// Delay jitter: each sample's delay is delay_s plus a whole number of ticks
// drawn uniformly from [0, delay_jitter_s] by its own seeded source (the
// noise streams are unchanged by it). Samples are released in arrival
// order, at most one per tick, so with jitter above the sample period they
// arrive out of order, as over a real network; the time stamp stays the
// time the pose was true.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <utility>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/random.hpp"
#include "kestrel/common/ring_deque.hpp"
#include "kestrel/model/rigid_body.hpp"
#include "kestrel/common/loop_messages.hpp"

namespace kestrel {

struct MotionCaptureParams {
  double rate_hz{200.0};
  double delay_s{0.010};
  double delay_jitter_s{0.0};        // extra delay, uniform in [0, jitter] [s]
  uint64_t jitter_seed{29};
  double position_noise_sigma{0.0};  // per world axis [m], in [0, 0.1]
  double attitude_noise_sigma{0.0};  // per body axis of the rotation vector [rad], in [0, 0.2]
  uint64_t seed{3};
  void validate(ParamCheck& check, double dt) const;
  static FieldTable<MotionCaptureParams> fields();  // names, limits, units (field_table.hpp)
};

class MotionCaptureSensor {
 public:
  MotionCaptureSensor(const MotionCaptureParams& p, double dt);

  // Called once per tick with the true state at that tick; returns the
  // measurement that becomes available at this tick, if any.
  std::optional<PoseMeasurement> update(int64_t tick, const RigidBodyState& truth);

  int64_t periodTicks() const { return period_ticks_; }
  int64_t delayTicks() const { return delay_ticks_; }

 private:
  double dt_;
  int64_t period_ticks_;
  int64_t delay_ticks_;
  double position_sigma_;
  double attitude_sigma_;
  GaussianSource rng_;
  int64_t jitter_ticks_;
  GaussianSource jitter_rng_;
  // Release tick, sample; by release. Sized for the samples taken within
  // one delay + jitter, which it holds at most unless releases (one a tick)
  // fall behind: then it grows.
  RingDeque<std::pair<int64_t, PoseMeasurement>> pending_;
};

}  // namespace kestrel
