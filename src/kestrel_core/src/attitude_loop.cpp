#include "kestrel/attitude_loop.hpp"

namespace kestrel {

AttitudeLoop::AttitudeLoop(const VehicleParams& nominal, const ComplementaryFilterParams& est,
                           const AttitudeLawParams& laws, double dt, AllocationMode allocation)
    : laws_(laws),
      inertia_(nominal.inertia()),
      estimator_(est),
      law_(makeAttitudeLaw(laws.law, laws, nominal.inertia())),
      mixer_(nominal, nominal.minRotorThrust(), nominal.maxRotorThrust()),
      allocation_(allocation),
      dt_(dt),
      rotors_(nominal.rotorCount()) {}

void AttitudeLoop::setLaw(AttitudeLawType type) {
  if (type == law_->type()) return;
  law_ = makeAttitudeLaw(type, laws_, inertia_);
  unallocated_.setZero();
}

RotorThrustSetpoint AttitudeLoop::update(const ImuReading& imu, const AttitudeSetpoint& sp) {
  estimator_.update(imu.gyro, imu.specific_force, dt_);
  RotorThrustSetpoint out;
  out.armed = sp.armed;
  if (!sp.armed) {
    out.thrust = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rotors_));
    law_->reset();
    unallocated_.setZero();
    return out;
  }
  AttitudeReference ref;
  ref.attitude = sp.attitude;
  ref.angular_velocity = sp.angular_velocity;
  const Eigen::Vector3d w = estimator_.angularVelocity(imu.gyro);
  const AttitudeLawOutput u = law_->update(estimator_.attitude(), w, ref, dt_, unallocated_);
  if (u.ok) torque_ = u.torque;
  else ++refused_;  // keep the last good torque: a refused input never reaches the rotors
  const Eigen::Vector4d wrench(sp.thrust, torque_.x(), torque_.y(), torque_.z());
  const AllocationResult a =
      allocation_ == AllocationMode::kMinimumThrust ? mixer_.allocateMinimumThrust(wrench) : mixer_.allocate(wrench);
  out.thrust = a.rotor_thrusts;
  out.unallocated = a.unallocated;
  unallocated_ = a.unallocated.tail<3>();
  return out;
}

}  // namespace kestrel
