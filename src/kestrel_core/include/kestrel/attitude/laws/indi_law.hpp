// Incremental nonlinear dynamic inversion ("indi", [smeur2016], in torque
// form as the loop's output is a body torque): the angular acceleration is
// measured (the derivative of the gyro through a second-order low-pass), the
// torque the rotors produce now is measured too (achieved torque: from the
// measured rotor speeds, or an actuator model of the commanded thrusts; the
// attitude loop provides it, attitude_loop.hpp), passed through the same
// filter so both are equally late, and the law asks only for the increment:
//   tau = tau_f + J (nu - w_dot_f),
//   nu  = Kd (w_ref - w) + w_dot_d,  w_ref = clamp(Kp / Kd e_R + w_d, max_rate),
// the attitude error e_R and the rate limit as quaternion_pd's (Kp = wn^2,
// Kd = 2 zeta wn per axis). Whatever else acts on the body (an unknown
// torque, a rotor thrusting less than modelled, the gyroscopic term) is in
// the measured acceleration and is cancelled without a model of it; the
// filter sets how quickly (its lag about 2 zeta_f / wn_f).
//
// Without an achieved torque given before an update (setAchievedTorque), the
// law takes its own last output as produced (a perfect, instant actuator).
#pragma once
#include "kestrel/attitude/attitude_law.hpp"
#include "kestrel/common/second_order_low_pass.hpp"
#include "kestrel/common/field_table.hpp"

namespace kestrel {

// Where the attitude loop takes the achieved torque from: the measured rotor
// speeds (k_F w^2 per rotor through the allocation matrix), or the commanded
// thrusts through a first-order lag (the "actuator model" INDI variant).
enum class IndiActuator { kRotorSpeed, kModel };
inline constexpr EnumNames<IndiActuator, 2> kIndiActuatorNames{
    {{{IndiActuator::kRotorSpeed, "rotor_speed"}, {IndiActuator::kModel, "model"}}}};
inline const char* toString(IndiActuator a) { return kIndiActuatorNames.toString(a); }

// The accelerometer increment on the thrust ([tal2021]'s acceleration INDI,
// onboard at the loop's rate; attitude_loop.hpp): off; collective (body z);
// vector (the whole thrust vector, in thrust_vector_yaw setpoint mode; in
// attitude_thrust mode it corrects the collective only).
enum class IndiThrustIncrement { kOff, kCollective, kVector };
inline constexpr EnumNames<IndiThrustIncrement, 3> kIndiThrustIncrementNames{
    {{{IndiThrustIncrement::kOff, "off"}, {IndiThrustIncrement::kCollective, "collective"},
      {IndiThrustIncrement::kVector, "vector"}}}};
inline const char* toString(IndiThrustIncrement a) { return kIndiThrustIncrementNames.toString(a); }

struct IndiParams {
  Eigen::Vector3d natural_frequency{18.0, 18.0, 6.0};  // attitude PD on nu [rad/s] roll, pitch, yaw
  Eigen::Vector3d damping{0.8, 0.8, 0.9};
  Eigen::Vector3d max_rate{6.0, 6.0, 3.0};             // body-rate reference clamp [rad/s]
  double filter_frequency{50.0};                       // second-order low-pass on gyro and torque [rad/s]
  double filter_damping{0.7};
  IndiActuator actuator{IndiActuator::kRotorSpeed};
  double actuator_time_constant{0.02};  // actuator model: commanded -> produced thrust lag [s]
  IndiThrustIncrement thrust_increment{IndiThrustIncrement::kOff};
  void validate(ParamCheck& check) const;         // through fields()
  static FieldTable<IndiParams> fields();         // names, limits, units (field_table.hpp)
};

class IndiLaw : public AttitudeLaw {
 public:
  IndiLaw(const IndiParams& p, const Eigen::Matrix3d& inertia);
  AttitudeLawType type() const override { return AttitudeLawType::kIndi; }
  bool usesAchievedTorque() const override { return true; }
  // The PD gains and rate limit from the next update (live tuning): natural
  // frequency, damping, max_rate. The filters keep their state and the
  // settings the law was built with (filter, actuator, thrust increment).
  void retune(const IndiParams& p);
  void reset() override {
    started_ = false;
    last_.setZero();
  }
  // The filtered angular acceleration and achieved torque of the last update.
  const Eigen::Vector3d& angularAcceleration() const { return rate_filter_.rate(); }
  const Eigen::Vector3d& filteredTorque() const { return torque_filter_.value(); }

 protected:
  Eigen::Vector3d compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                          double dt, const Eigen::Vector3d& unallocated) override;

 private:
  IndiParams p_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d kp_, kd_;
  SecondOrderLowPass3 rate_filter_, torque_filter_;
  Eigen::Vector3d last_{Eigen::Vector3d::Zero()};  // last output (the achieved torque when none is given)
  bool started_{false};
};

}  // namespace kestrel
