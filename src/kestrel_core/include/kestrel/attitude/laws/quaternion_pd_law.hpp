// Quaternion attitude law ("quaternion_pd"): proportional on the short-way
// rotation error, derivative on the body-rate error, plus the gyroscopic
// term, so the closed loop is a decoupled second-order system per axis:
//   tau = J (Kp e_R + Kd (w_d - w) + w_dot_d) + w x J w
// with Kp = wn^2, Kd = 2 zeta wn per axis ([schoellig2021]'s second-order tuning).
// Written as a rate loop, the attitude error asks for a body rate limited to
// max_rate, so large errors (up to 180 deg) are flown at a bounded rate.
#pragma once
#include "kestrel/common/field_table.hpp"
#include "kestrel/attitude/attitude_law.hpp"

namespace kestrel {

struct QuaternionPdParams {
  Eigen::Vector3d natural_frequency{18.0, 18.0, 6.0};  // [rad/s] roll, pitch, yaw
  Eigen::Vector3d damping{0.8, 0.8, 0.9};
  Eigen::Vector3d max_rate{6.0, 6.0, 3.0};             // body-rate reference clamp [rad/s]
  void validate(ParamCheck& check) const;  // through fields()
  static FieldTable<QuaternionPdParams> fields();  // names, limits, units (field_table.hpp)
};

// The angular acceleration this shape asks for (also the demand nu of the
// incremental law, indi_law.hpp): Kd (clamp(Kp / Kd e_R + w_d, max_rate) - w) + w_dot_d.
Eigen::Vector3d rateLimitedPdAcceleration(const Eigen::Vector3d& kp, const Eigen::Vector3d& kd,
                                          const Eigen::Vector3d& max_rate, const Eigen::Quaterniond& q,
                                          const Eigen::Vector3d& w, const AttitudeReference& ref);

class QuaternionPdLaw : public AttitudeLaw {
 public:
  QuaternionPdLaw(const QuaternionPdParams& p, const Eigen::Matrix3d& inertia);
  AttitudeLawType type() const override { return AttitudeLawType::kQuaternionPd; }
  // New gains from the next update (live tuning); the law has no state to keep.
  void retune(const QuaternionPdParams& p);

 protected:
  Eigen::Vector3d compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                          double dt, const Eigen::Vector3d& unallocated) override;

 private:
  QuaternionPdParams p_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d kp_;
  Eigen::Vector3d kd_;
};

}  // namespace kestrel
