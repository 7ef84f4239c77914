#include "kestrel/attitude/attitude_loop.hpp"

#include <algorithm>

#include "kestrel/common/so3.hpp"

namespace kestrel {

AttitudeLoop::AttitudeLoop(const VehicleParams& nominal, const ComplementaryFilterParams& est,
                           const AttitudeLawParams& laws, double dt, AllocationMode allocation)
    : laws_(laws),
      inertia_(nominal.inertia()),
      estimator_(est),
      law_(makeAttitudeLaw(laws.law, laws, nominal.inertia())),
      mixer_(nominal, nominal.minRotorThrust(), nominal.maxRotorThrust()),
      fallback_(laws.setpoint_loss, nominal.mass, nominal.gravity),
      allocation_(allocation),
      dt_(dt),
      rotors_(nominal.rotorCount()) {
  allocation_result_.rotor_thrusts.setZero(static_cast<Eigen::Index>(rotors_));
  out_.thrust.setZero(static_cast<Eigen::Index>(rotors_));
}

void AttitudeLoop::setLaw(AttitudeLawType type) {
  if (type == law_->type()) return;
  law_ = makeAttitudeLaw(type, laws_, inertia_);
  unallocated_.setZero();
}

const RotorThrustSetpoint& AttitudeLoop::update(const ImuReading& imu, const AttitudeSetpoint& newest, double t,
                                                const RigidBodyState* truth) {
  if (newest.mocap_valid) estimator_.addAttitudeMeasurement(newest.mocap_attitude, newest.mocap_stamp);
  estimator_.update(imu.gyro, imu.specific_force, dt_, t);
  const bool use_truth = estimator_.params().source == AttitudeSource::kTruth && truth;
  attitude_ = use_truth ? truth->attitude : estimator_.attitude();
  const Eigen::Vector3d w = use_truth ? truth->angular_velocity : estimator_.angularVelocity(imu.gyro);
  const AttitudeSetpoint& sp = fallback_.apply(newest, t, attitude_, imu.specific_force, dt_);
  RotorThrustSetpoint& out = out_;
  out.armed = sp.armed;
  if (!sp.armed) {
    out.thrust.setZero();
    out.unallocated.setZero();
    law_->reset();
    unallocated_.setZero();
    return out;
  }
  AttitudeReference ref;
  ref.angular_velocity = sp.angular_velocity;
  ref.angular_acceleration = sp.angular_acceleration;
  double collective = sp.thrust;
  if (sp.mode == AttitudeSetpointMode::kThrustVectorYaw) {
    ref.attitude = attitudeOfThrustVector(sp.thrust_vector, sp.yaw);
    collective = std::max(0.0, sp.thrust_vector.dot(attitude_ * Eigen::Vector3d::UnitZ()));
  } else {
    ref.attitude = sp.attitude;
  }
  const AttitudeLawOutput u = law_->update(attitude_, w, ref, dt_, unallocated_);
  if (u.ok) torque_ = u.torque;
  else ++refused_;  // keep the last good torque: a refused input never reaches the rotors
  const Eigen::Vector4d wrench(collective, torque_.x(), torque_.y(), torque_.z());
  AllocationResult& a = allocation_result_;
  if (allocation_ == AllocationMode::kMinimumThrust) mixer_.allocateMinimumThrust(wrench, a);
  else mixer_.allocate(wrench, a);
  out.thrust = a.rotor_thrusts;
  out.unallocated = a.unallocated;
  unallocated_ = a.unallocated.tail<3>();
  return out;
}

}  // namespace kestrel
