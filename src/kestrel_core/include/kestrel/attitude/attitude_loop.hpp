// The onboard 1 kHz loop: attitude estimate from the IMU, the selected
// attitude law to body torques, allocation to per-rotor thrusts. The law can
// be switched in flight (setLaw); the new one starts clean. The torque the
// mixer could not allocate last tick goes back to the law (anti-windup).
// When the setpoints stop coming, the loop flies level and descends on its
// own (setpoint_loss.hpp, AttitudeLawParams::setpoint_loss).
//
// The achieved torque, for the incremental law (indi): from the measured
// rotor speeds when the chain hands them over (k_F w^2 per rotor through the
// allocation matrix, indi.actuator rotor_speed), or from the thrusts the loop
// commanded through a first-order lag (indi.actuator model, and whenever the
// speeds are missing or not finite: counted, actuatorModelTicks()). The
// model runs every tick, whichever law flies, so a law switched in finds it
// warm. With indi.thrust_increment, the INDI law also corrects the
// collective (or, in thrust_vector_yaw mode, the whole thrust vector) with
// the accelerometer: thrust + (T_f e_z - m a_f), the produced thrust and the
// specific force through the law's filter, so what the setpoint asks for is
// the specific force, whatever else pushes the vehicle ([tal2021]).
#pragma once
#include <memory>

#include "kestrel/attitude/attitude_estimator.hpp"
#include "kestrel/attitude/law_registry.hpp"
#include "kestrel/common/loop_messages.hpp"
#include "kestrel/attitude/mixer.hpp"
#include "kestrel/attitude/setpoint_loss.hpp"
#include "kestrel/common/second_order_low_pass.hpp"

namespace kestrel {

class AttitudeLoop {
 public:
  AttitudeLoop(const VehicleParams& nominal, const ComplementaryFilterParams& est, const AttitudeLawParams& laws,
               double dt, AllocationMode allocation = AllocationMode::kPriority);

  // t: time of the IMU sample [s]; truth: the simulator's state, read only
  // by the estimator source `truth` (may be null otherwise). The setpoint
  // is the loop's own (valid until the next update): no allocation per tick.
  // rotor_speeds: the rotor speeds measured this tick [rad/s] (the ESCs'
  // feedback), or nullptr (the achieved torque then comes from the model).
  const RotorThrustSetpoint& update(const ImuReading& imu, const AttitudeSetpoint& sp, double t,
                                    const RigidBodyState* truth = nullptr,
                                    const Eigen::VectorXd* rotor_speeds = nullptr);
  // Attitude and body rate the law saw last tick (the estimate, or the truth).
  const Eigen::Quaterniond& attitude() const { return attitude_; }
  void setLaw(AttitudeLawType type);
  // Every law's gains from the next update (live tuning): the law flying
  // takes its new gains and keeps its state (integrals, filters), the
  // estimator and the mixer are untouched; a law switched in later starts
  // with them. Which law flies (laws.law) and setpoint_loss are not changed
  // here. No allocation. The caller validates first (AttitudeLawParams::validate).
  void retune(const AttitudeLawParams& laws);
  // The gains retune() last set (or the loop was built with).
  const AttitudeLawParams& lawParams() const { return laws_; }

  AttitudeLawType law() const { return law_->type(); }
  const ComplementaryFilter& estimator() const { return estimator_; }
  const Mixer& mixer() const { return mixer_; }
  const Eigen::Vector3d& torque() const { return torque_; }  // last commanded [N m]
  long refusedTicks() const { return refused_; }             // ticks the law refused its inputs
  const SetpointLossFallback& setpointLoss() const { return fallback_; }
  // The torque the rotors produced this tick as the loop reckons it [N m],
  // and the ticks it had to take it from the model though rotor_speed was asked for.
  const Eigen::Vector3d& achievedTorque() const { return achieved_; }
  long actuatorModelTicks() const { return actuator_model_ticks_; }
  // The collective / thrust-vector correction of the thrust increment last tick (body) [N].
  const Eigen::Vector3d& thrustCorrection() const { return thrust_correction_; }

 private:
  void reckonAchieved(const Eigen::VectorXd* rotor_speeds);  // produced_, achieved_ of this tick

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
  // Achieved torque: per-rotor produced thrust (measured or modelled), the
  // model's lagged commands, the torque rows of the allocation matrix.
  Eigen::MatrixXd torque_map_;
  Eigen::VectorXd produced_, modelled_;
  double model_alpha_;
  double thrust_coefficient_;
  double mass_;
  Eigen::Vector3d achieved_{Eigen::Vector3d::Zero()};
  long actuator_model_ticks_{0};
  // Thrust increment: produced thrust (body) and m * specific force through the INDI filter.
  SecondOrderLowPass3 thrust_filter_, force_filter_;
  bool thrust_filters_started_{false};
  Eigen::Vector3d thrust_correction_{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude_{Eigen::Quaterniond::Identity()};
  AllocationResult allocation_result_;  // the mixer's, per-rotor vectors sized once
  RotorThrustSetpoint out_;
};

}  // namespace kestrel
