#include "kestrel_runner/tick_log.hpp"

#include <iomanip>

namespace kestrel_runner {

TickLog::TickLog(const std::string& path, size_t rotors, bool controller_columns)
    : out_(path), rotors_(rotors), controller_(controller_columns) {
  if (!out_) return;
  out_ << "tick,t,px,py,pz,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz";
  for (size_t i = 0; i < rotors_; ++i) out_ << ",rotor_speed" << i;
  for (size_t i = 0; i < rotors_; ++i) out_ << ",motor_command" << i;
  out_ << ",wind_x,wind_y,wind_z";
  if (controller_) {
    out_ << ",armed,est_px,est_py,est_pz,est_vx,est_vy,est_vz,ref_px,ref_py,ref_pz,ref_yaw";
    for (size_t i = 0; i < rotors_; ++i) out_ << ",thrust_sp" << i;
  }
  out_ << '\n' << std::setprecision(17);
}

void TickLog::write(const TickRecord& r) {
  auto vec = [this](const Eigen::Vector3d& v) { out_ << ',' << v.x() << ',' << v.y() << ',' << v.z(); };
  auto list = [this](const Eigen::VectorXd& v) {
    for (size_t i = 0; i < rotors_; ++i) out_ << ',' << (static_cast<Eigen::Index>(i) < v.size() ? v[static_cast<Eigen::Index>(i)] : 0.0);
  };
  out_ << r.tick << ',' << r.t;
  vec(r.position);
  vec(r.velocity);
  out_ << ',' << r.attitude.w() << ',' << r.attitude.x() << ',' << r.attitude.y() << ',' << r.attitude.z();
  vec(r.angular_velocity);
  list(r.rotor_speeds);
  list(r.motor_commands);
  vec(r.wind);
  if (controller_) {
    out_ << ',' << (r.armed ? 1 : 0);
    vec(r.estimate_position);
    vec(r.estimate_velocity);
    vec(r.reference_position);
    out_ << ',' << r.reference_yaw;
    list(r.thrust_setpoints);
  }
  out_ << '\n';
}

}  // namespace kestrel_runner
