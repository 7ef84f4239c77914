#include "kestrel/attitude_loop.hpp"

namespace kestrel {

AttitudeLoop::AttitudeLoop(const VehicleParams& nominal, const ComplementaryFilterParams& est,
                           const QuaternionAttitudeParams& ctl, double dt)
    : estimator_(est),
      controller_(ctl, nominal.inertia()),
      mixer_(nominal, nominal.minRotorThrust(), nominal.maxRotorThrust()),
      dt_(dt),
      rotors_(nominal.rotorCount()) {}

RotorThrustSetpoint AttitudeLoop::update(const ImuReading& imu, const AttitudeSetpoint& sp) {
  estimator_.update(imu.gyro, imu.specific_force, dt_);
  RotorThrustSetpoint out;
  out.armed = sp.armed;
  if (!sp.armed) {
    out.thrust = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rotors_));
    return out;
  }
  AttitudeReference ref;
  ref.attitude = sp.attitude;
  ref.angular_velocity = sp.angular_velocity;
  const Eigen::Vector3d w = estimator_.angularVelocity(imu.gyro);
  const Eigen::Vector3d torque = controller_.update(estimator_.attitude(), w, ref);
  const AllocationResult a = mixer_.allocate(Eigen::Vector4d(sp.thrust, torque.x(), torque.y(), torque.z()));
  out.thrust = a.rotor_thrusts;
  out.unallocated = a.unallocated;
  return out;
}

}  // namespace kestrel
