// Cascaded reduced-attitude and body-rate control ([schoellig2021], after the
// Flying Machine Arena): the thrust direction (third column of R, R13, R23)
// is shaped as a first-order system towards the desired one,
//   R13_dot = (R13_d - R13) / tau_tilt,  R23_dot likewise,
// and turned into roll and pitch rates by the rotational kinematics
//   [p_d; q_d] = 1 / R33 [R21, -R11; R22, -R12] [R13_dot; R23_dot]
// ([schoellig2021]'s formula). Those equations only see R13, R23, so they cannot
// tell upright from upside down and are singular at R33 = 0; beyond a 60
// degree tilt error (or with R33 < 0.5) the law shapes the same thrust
// direction along the great circle instead (rate = angle / tau_tilt about
// b3 x b3_d), which to first order is the seed's law. Yaw: r_d = heading
// error / tau_yaw. Then the body-rate loop of [schoellig2021],
//   tau = J (w_d - w) / tau_rate + w x J w.
#pragma once
#include "kestrel/common/field_table.hpp"
#include "kestrel/attitude/attitude_law.hpp"

namespace kestrel {

struct ReducedAttitudeParams {
  double tilt_time_constant{0.12};                    // tau_13 = tau_23 [s]
  double yaw_time_constant{0.4};                      // [s]
  Eigen::Vector3d rate_time_constant{0.03, 0.03, 0.06};  // tau_p, tau_q, tau_r [s]
  Eigen::Vector3d max_rate{6.0, 6.0, 3.0};            // [rad/s]
  void validate(ParamCheck& check) const;  // through fields()
  static FieldTable<ReducedAttitudeParams> fields();  // names, limits, units (field_table.hpp)
};

class ReducedAttitudeLaw : public AttitudeLaw {
 public:
  ReducedAttitudeLaw(const ReducedAttitudeParams& p, const Eigen::Matrix3d& inertia) : p_(p), inertia_(inertia) {}
  AttitudeLawType type() const override { return AttitudeLawType::kReducedAttitude; }
  void retune(const ReducedAttitudeParams& p) { p_ = p; }  // from the next update (live tuning)
  // The rate the outer (reduced-attitude) loop asks for, last update [rad/s].
  const Eigen::Vector3d& rateSetpoint() const { return rate_sp_; }

 protected:
  Eigen::Vector3d compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                          double dt, const Eigen::Vector3d& unallocated) override;

 private:
  ReducedAttitudeParams p_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d rate_sp_{Eigen::Vector3d::Zero()};
};

}  // namespace kestrel
