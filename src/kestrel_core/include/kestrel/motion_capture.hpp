// Motion-capture pose sensor: samples the true pose at a fixed rate and
// releases each sample a fixed delay later, all in simulation ticks so that
// the same run always sees the same measurements.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>

#include "kestrel/param_check.hpp"
#include "kestrel/rigid_body.hpp"

namespace kestrel {

struct MotionCaptureParams {
  double rate_hz{200.0};
  double delay_s{0.010};
  void validate(ParamCheck& check, double dt) const;
};

struct PoseMeasurement {
  double stamp{0.0};  // time the pose was true [s]
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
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
  std::deque<std::pair<int64_t, PoseMeasurement>> pending_;  // release tick, sample
};

}  // namespace kestrel
