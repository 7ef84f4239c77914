// What the onboard loop flies when its attitude setpoints stop coming (the
// position controller, the predictor or the uplink gone): level, with the
// last heading, descending at descent_rate, motors off after motors_off_s.
// It is the attitude loop's answer to setpoint loss in the failsafe design
// (docs/safety.md); the ESC's watchdog answers the loss of the attitude
// loop itself.
//
// The loop has no position or velocity of its own, only the IMU: the
// vertical speed is the accelerometer's specific force turned into the world
// frame (with the loop's attitude estimate), minus gravity, integrated from
// the moment the setpoints stopped (the vehicle is taken to be near hover
// then, as a position loop leaves it). An accelerometer bias b makes that
// speed wrong by b t: 0.05 m/s^2 is 0.25 m/s after 5 s. It is a descent to
// the ground, not a landing: it does not know the ground, so the motors
// stop motors_off_s after the loss (the descent from the fence ceiling at
// descent_rate, with margin), whether or not the vehicle is down.
//
// Entering and leaving are blended over blend_s (attitude by slerp, thrust
// and feed-forward linearly), so a setpoint that comes back after a gap
// takes over without a jump.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/loop_messages.hpp"
#include "kestrel/common/param_check.hpp"

namespace kestrel {

struct SetpointLossParams {
  double timeout_s{0.1};      // setpoint age that starts it [s] (the uplink is 5 ms; its realtime tail a few)
  double descent_rate{0.5};   // [m/s]
  double speed_gain{2.0};     // vertical speed error -> acceleration [1/s]
  double max_accel{2.0};      // |commanded vertical acceleration| [m/s^2]
  double motors_off_s{20.0};  // after the loss [s]
  double blend_s{0.3};        // in and out [s]
  void validate(ParamCheck& check) const;
  static FieldTable<SetpointLossParams> fields();  // names, limits, units (field_table.hpp)
};

class SetpointLossFallback {
 public:
  SetpointLossFallback(const SetpointLossParams& p, double mass, double gravity) : p_(p), mass_(mass), g_(gravity) {}

  // sp: the newest setpoint the loop has (its stamp says when it was
  // issued); t: now; attitude, specific_force: the loop's estimate and the
  // accelerometer (body). Returns sp itself while it is fresh and no blend
  // runs, else the fallback's setpoint (valid until the next call).
  const AttitudeSetpoint& apply(const AttitudeSetpoint& sp, double t, const Eigen::Quaterniond& attitude,
                                const Eigen::Vector3d& specific_force, double dt);

  bool active() const { return active_; }
  long activations() const { return activations_; }
  double verticalSpeed() const { return vz_; }  // the accelerometer's, since the loss [m/s]

 private:
  SetpointLossParams p_;
  double mass_, g_;
  bool active_{false};
  long activations_{0};
  double since_{0.0};   // when the setpoints stopped [s]
  double weight_{0.0};  // 0: the setpoint, 1: the fallback
  double vz_{0.0};
  double yaw_{0.0};
  AttitudeSetpoint out_;
};

}  // namespace kestrel
