#include "kestrel/attitude/attitude_loop.hpp"

#include <algorithm>
#include <cmath>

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
      rotors_(nominal.rotorCount()),
      torque_map_(mixer_.allocationMatrix().bottomRows(3)),
      produced_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nominal.rotorCount()))),
      modelled_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nominal.rotorCount()))),
      model_alpha_(1.0 - std::exp(-dt / laws.indi.actuator_time_constant)),
      thrust_coefficient_(nominal.thrust_coefficient),
      mass_(nominal.mass),
      thrust_filter_(laws.indi.filter_frequency, laws.indi.filter_damping),
      force_filter_(laws.indi.filter_frequency, laws.indi.filter_damping) {
  allocation_result_.rotor_thrusts.setZero(static_cast<Eigen::Index>(rotors_));
  out_.thrust.setZero(static_cast<Eigen::Index>(rotors_));
}

void AttitudeLoop::reckonAchieved(const Eigen::VectorXd* speeds) {
  // The model: last tick's command (what the ESCs have been flying since) through the lag.
  modelled_ += model_alpha_ * (out_.thrust - modelled_);
  const bool measured = laws_.indi.actuator == IndiActuator::kRotorSpeed;
  if (measured && speeds && speeds->size() == produced_.size() && speeds->allFinite()) {
    produced_ = thrust_coefficient_ * speeds->cwiseAbs2();
  } else {
    if (measured && law_->usesAchievedTorque()) ++actuator_model_ticks_;
    produced_ = modelled_;
  }
  // Column by column (what Eigen's general kernel sums too, without its
  // dispatch, which cost more than the product at this size).
  achieved_.setZero();
  for (Eigen::Index i = 0; i < produced_.size(); ++i) achieved_ += torque_map_.col(i) * produced_[i];
}

void AttitudeLoop::setLaw(AttitudeLawType type) {
  if (type == law_->type()) return;
  law_ = makeAttitudeLaw(type, laws_, inertia_);
  unallocated_.setZero();
  thrust_filters_started_ = false;
}

void AttitudeLoop::retune(const AttitudeLawParams& p) {
  laws_.quaternion_pd = p.quaternion_pd;
  laws_.euler_pid = p.euler_pid;
  laws_.backstepping = p.backstepping;
  laws_.sliding_mode = p.sliding_mode;
  laws_.geometric = p.geometric;
  laws_.reduced_attitude = p.reduced_attitude;
  // The incremental law's filter and actuator settings stay those it was built with.
  laws_.indi.natural_frequency = p.indi.natural_frequency;
  laws_.indi.damping = p.indi.damping;
  laws_.indi.max_rate = p.indi.max_rate;
  AttitudeLaw* law = law_.get();
  switch (law->type()) {
    case AttitudeLawType::kQuaternionPd: static_cast<QuaternionPdLaw*>(law)->retune(laws_.quaternion_pd); break;
    case AttitudeLawType::kEulerPid: static_cast<EulerPidLaw*>(law)->retune(laws_.euler_pid); break;
    case AttitudeLawType::kBackstepping: static_cast<BacksteppingLaw*>(law)->retune(laws_.backstepping); break;
    case AttitudeLawType::kSlidingMode: static_cast<SlidingModeLaw*>(law)->retune(laws_.sliding_mode); break;
    case AttitudeLawType::kGeometric: static_cast<GeometricLaw*>(law)->retune(laws_.geometric); break;
    case AttitudeLawType::kReducedAttitude:
      static_cast<ReducedAttitudeLaw*>(law)->retune(laws_.reduced_attitude);
      break;
    case AttitudeLawType::kIndi: static_cast<IndiLaw*>(law)->retune(laws_.indi); break;
  }
}

const RotorThrustSetpoint& AttitudeLoop::update(const ImuReading& imu, const AttitudeSetpoint& newest, double t,
                                                const RigidBodyState* truth, const Eigen::VectorXd* rotor_speeds) {
  reckonAchieved(rotor_speeds);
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
    thrust_filters_started_ = false;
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
  if (law_->type() == AttitudeLawType::kIndi && laws_.indi.thrust_increment != IndiThrustIncrement::kOff) {
    // The produced thrust (body z) and the measured force, equally filtered:
    // their difference is what pushes the vehicle besides its rotors' thrust.
    const Eigen::Vector3d thrust_body(0.0, 0.0, produced_.sum());
    const Eigen::Vector3d force_body = mass_ * imu.specific_force;
    if (!thrust_filters_started_) {
      thrust_filter_.reset(thrust_body);
      force_filter_.reset(force_body);
      thrust_filters_started_ = true;
    }
    thrust_filter_.update(thrust_body, dt_);
    force_filter_.update(force_body, dt_);
    thrust_correction_ = thrust_filter_.value() - force_filter_.value();
    if (!thrust_correction_.allFinite() || fallback_.active()) {
      thrust_correction_.setZero();  // the fallback flies its own thrust
    } else if (laws_.indi.thrust_increment == IndiThrustIncrement::kVector &&
               sp.mode == AttitudeSetpointMode::kThrustVectorYaw) {
      const Eigen::Vector3d vector = sp.thrust_vector + attitude_ * thrust_correction_;
      ref.attitude = attitudeOfThrustVector(vector, sp.yaw);
      collective = std::max(0.0, vector.dot(attitude_ * Eigen::Vector3d::UnitZ()));
    } else {
      thrust_correction_.head<2>().setZero();
      collective = std::max(0.0, collective + thrust_correction_.z());
    }
  }
  law_->setAchievedTorque(achieved_);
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
