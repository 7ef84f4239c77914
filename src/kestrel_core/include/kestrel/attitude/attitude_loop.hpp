// The onboard 1 kHz loop: attitude estimate from the IMU, the selected
// attitude law to body torques, allocation to per-rotor thrusts. The law can
// be switched in flight (setLaw); the new one starts clean. The torque the
// mixer could not allocate last tick goes back to the law (anti-windup).
// When the setpoints stop coming, the loop flies level and descends on its
// own (setpoint_loss.hpp, AttitudeLawParams::setpoint_loss).
#pragma once
#include <memory>

#include "kestrel/attitude/attitude_estimator.hpp"
#include "kestrel/attitude/law_registry.hpp"
#include "kestrel/common/loop_messages.hpp"
#include "kestrel/attitude/mixer.hpp"
#include "kestrel/attitude/setpoint_loss.hpp"

namespace kestrel {

class AttitudeLoop {
 public:
  AttitudeLoop(const VehicleParams& nominal, const ComplementaryFilterParams& est, const AttitudeLawParams& laws,
               double dt, AllocationMode allocation = AllocationMode::kPriority);

  // t: time of the IMU sample [s]; truth: the simulator's state, read only
  // by the estimator source `truth` (may be null otherwise). The setpoint
  // is the loop's own (valid until the next update): no allocation per tick.
  const RotorThrustSetpoint& update(const ImuReading& imu, const AttitudeSetpoint& sp, double t,
                                    const RigidBodyState* truth = nullptr);
  // Attitude and body rate the law saw last tick (the estimate, or the truth).
  const Eigen::Quaterniond& attitude() const { return attitude_; }
  void setLaw(AttitudeLawType type);

  AttitudeLawType law() const { return law_->type(); }
  const ComplementaryFilter& estimator() const { return estimator_; }
  const Mixer& mixer() const { return mixer_; }
  const Eigen::Vector3d& torque() const { return torque_; }  // last commanded [N m]
  long refusedTicks() const { return refused_; }             // ticks the law refused its inputs
  const SetpointLossFallback& setpointLoss() const { return fallback_; }

 private:
  AttitudeLawParams laws_;
  Eigen::Matrix3d inertia_;
  ComplementaryFilter estimator_;
  std::unique_ptr<AttitudeLaw> law_;
  Mixer mixer_;
  SetpointLossFallback fallback_;
  AllocationMode allocation_;
  double dt_;
  size_t rotors_;
  Eigen::Vector3d torque_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d unallocated_{Eigen::Vector3d::Zero()};
  long refused_{0};
  Eigen::Quaterniond attitude_{Eigen::Quaterniond::Identity()};
  AllocationResult allocation_result_;  // the mixer's, per-rotor vectors sized once
  RotorThrustSetpoint out_;
};

}  // namespace kestrel
