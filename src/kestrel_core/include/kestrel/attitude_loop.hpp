// The onboard 1 kHz loop: attitude estimate from the IMU, attitude control
// to body torques, allocation to per-rotor thrusts.
#pragma once
#include "kestrel/attitude_control.hpp"
#include "kestrel/attitude_estimator.hpp"
#include "kestrel/loop_messages.hpp"
#include "kestrel/mixer.hpp"
#include "kestrel/simulator.hpp"

namespace kestrel {

class AttitudeLoop {
 public:
  AttitudeLoop(const VehicleParams& nominal, const ComplementaryFilterParams& est,
               const QuaternionAttitudeParams& ctl, double dt);

  RotorThrustSetpoint update(const ImuReading& imu, const AttitudeSetpoint& sp);

  const ComplementaryFilter& estimator() const { return estimator_; }
  const Mixer& mixer() const { return mixer_; }

 private:
  ComplementaryFilter estimator_;
  QuaternionAttitudeController controller_;
  Mixer mixer_;
  double dt_;
  size_t rotors_;
};

}  // namespace kestrel
