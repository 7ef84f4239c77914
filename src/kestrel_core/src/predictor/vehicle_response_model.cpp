#include "kestrel/predictor/vehicle_response_model.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

void VehicleResponseParams::validate(ParamCheck& check, const std::string& prefix) const {
  check.inRange(prefix + ".dt", dt, 1e-5, 0.02);
  check.positive(prefix + ".thrust_time_constant", thrust_time_constant);
  check.positive(prefix + ".attitude_time_constant", attitude_time_constant);
  check.inRange(prefix + ".attitude_feedforward_lag", feedforward_lag, 0.0, attitude_time_constant);
  check.positive(prefix + ".mass", mass);
}

VehicleResponseModel::VehicleResponseModel(const VehicleResponseParams& p)
    : p_(p),
      k_thrust_(1.0 - std::exp(-p.dt / p.thrust_time_constant)),
      k_attitude_(1.0 - std::exp(-p.dt / p.attitude_time_constant)) {}

ResponseCommand VehicleResponseModel::command(double thrust, const Eigen::Quaterniond& attitude,
                                              const Eigen::Vector3d& angular_velocity) const {
  ResponseCommand c;
  c.thrust = std::isfinite(thrust) ? thrust : 0.0;
  c.target = attitude.coeffs().allFinite() && attitude.norm() > 0.5 ? attitude.normalized()
                                                                     : Eigen::Quaterniond::Identity();
  const double advance = std::max(0.0, p_.attitude_time_constant - p_.feedforward_lag);
  const Eigen::Vector3d lead = angular_velocity.allFinite() ? Eigen::Vector3d(angular_velocity * advance)
                                                            : Eigen::Vector3d::Zero();
  const double angle = lead.norm();
  if (angle > 1e-12) c.target = (c.target * Eigen::Quaterniond(Eigen::AngleAxisd(angle, lead / angle))).normalized();
  return c;
}

Eigen::Vector3d VehicleResponseModel::step(ResponseState& s, const ResponseCommand* c) const {
  s.thrust += k_thrust_ * ((c ? c->thrust : 0.0) - s.thrust);
  if (c) {
    const Eigen::Quaterniond& q = c->target;
    const Eigen::Vector4d goal =
        s.attitude.coeffs().dot(q.coeffs()) < 0.0 ? Eigen::Vector4d(-q.coeffs()) : Eigen::Vector4d(q.coeffs());
    s.attitude.coeffs() += k_attitude_ * (goal - s.attitude.coeffs());
    s.attitude.normalize();
  }
  return s.attitude * Eigen::Vector3d(0.0, 0.0, s.thrust / p_.mass);
}

}  // namespace kestrel
