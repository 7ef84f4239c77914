#include "kestrel_nodes/lcm_codec.hpp"

#include <vector>

namespace kestrel_nodes {

namespace {

void put(const Eigen::Vector3d& v, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}
// Quaternions as (w, x, y, z).
void put(const Eigen::Quaterniond& q, double out[4]) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}
// Into a message's vector: its storage is kept when the length stays.
void values(const Eigen::VectorXd& v, std::vector<double>& out) {
  if (out.size() != static_cast<size_t>(v.size())) out.resize(static_cast<size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) out[static_cast<size_t>(i)] = v[i];
}
template <typename Lcm>
void stamp(const TickStamp& s, Lcm& out) {
  out.tick = s.tick;
  out.t = s.t;
  out.origin_ns = s.origin_ns;
}

Eigen::Vector3d vec3(const double in[3]) { return Eigen::Vector3d(in[0], in[1], in[2]); }
Eigen::Quaterniond quat(const double in[4]) { return Eigen::Quaterniond(in[0], in[1], in[2], in[3]); }
// Into an existing vector: resized only when the length changes.
void take(const std::vector<double>& v, Eigen::VectorXd& out) {
  if (out.size() != static_cast<Eigen::Index>(v.size())) out.resize(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[i];
}
// Into a vector of length n: zeros when the message has another length.
void takeOrZero(const std::vector<double>& v, size_t n, Eigen::VectorXd& out) {
  if (out.size() != static_cast<Eigen::Index>(n)) out.resize(static_cast<Eigen::Index>(n));
  if (v.size() != n) out.setZero();
  else for (size_t i = 0; i < n; ++i) out[static_cast<Eigen::Index>(i)] = v[i];
}

Decoded refused(const char* field, std::string problem) { return Decoded{field, std::move(problem)}; }

}  // namespace

// --- imu_t ------------------------------------------------------------------

void LcmCodec::encode(const TickStamp& st, const ImuMessage& m, kestrel_lcm::imu_t& o) const {
  stamp(st, o);
  put(m.reading.gyro, o.gyro);
  put(m.reading.specific_force, o.specific_force);
  put(m.truth.attitude, o.truth_attitude);
  put(m.truth.angular_velocity, o.truth_angular_velocity);
}

Decoded LcmCodec::decode(const kestrel_lcm::imu_t& m, ImuMessage& out) const {
  out.reading.gyro = vec3(m.gyro);
  out.reading.specific_force = vec3(m.specific_force);
  out.truth.attitude = quat(m.truth_attitude);
  out.truth.angular_velocity = vec3(m.truth_angular_velocity);
  return {};
}

// --- mocap_t ----------------------------------------------------------------

void LcmCodec::encode(const TickStamp& st, const MocapMessage& m, kestrel_lcm::mocap_t& o) const {
  stamp(st, o);
  o.has_measurement = m.has_value();
  o.stamp = m ? m->stamp : 0.0;
  put(m ? m->position : Eigen::Vector3d::Zero().eval(), o.position);
  put(m ? m->attitude : Eigen::Quaterniond::Identity(), o.attitude);
}

Decoded LcmCodec::decode(const kestrel_lcm::mocap_t& m, MocapMessage& out) const {
  if (m.has_measurement) out = kestrel::PoseMeasurement{m.stamp, vec3(m.position), quat(m.attitude)};
  else out.reset();
  return {};
}

// --- rotor_feedback_t ---------------------------------------------------------

void LcmCodec::encode(const TickStamp& st, const RotorFeedback& m, kestrel_lcm::rotor_feedback_t& o) const {
  stamp(st, o);
  o.n = static_cast<int32_t>(m.speed.size());
  values(m.speed, o.speed);
  values(m.power, o.power);
}

Decoded LcmCodec::decode(const kestrel_lcm::rotor_feedback_t& m, RotorFeedback& out) const {
  takeOrZero(m.speed, rotors_, out.speed);
  takeOrZero(m.power, rotors_, out.power);
  return {};
}

// --- motor_command_t ----------------------------------------------------------

void LcmCodec::encode(const TickStamp& st, const MotorCommand& m, kestrel_lcm::motor_command_t& o) const {
  stamp(st, o);
  o.n = static_cast<int32_t>(m.command.size());
  values(m.command, o.command);
  values(m.speed_setpoint, o.speed_setpoint);
}

Decoded LcmCodec::decode(const kestrel_lcm::motor_command_t& m, MotorCommand& out) const {
  if (m.n < 0 || static_cast<size_t>(m.n) != rotors_)
    return refused("n", std::to_string(m.n) + " rotors, the vehicle has " + std::to_string(rotors_));
  take(m.command, out.command);
  if (!out.command.allFinite()) return refused("command", "not finite");
  take(m.speed_setpoint, out.speed_setpoint);
  return {};
}

// --- rotor_thrust_setpoint_t ----------------------------------------------------

void LcmCodec::encode(const TickStamp& st, const kestrel::RotorThrustSetpoint& m, kestrel_lcm::rotor_thrust_setpoint_t& o) const {
  stamp(st, o);
  o.armed = m.armed;
  o.n = static_cast<int32_t>(m.thrust.size());
  values(m.thrust, o.thrust);
  for (int i = 0; i < 4; ++i) o.unallocated[i] = m.unallocated[i];
}

Decoded LcmCodec::decode(const kestrel_lcm::rotor_thrust_setpoint_t& m, kestrel::RotorThrustSetpoint& out) const {
  out.armed = m.armed;
  take(m.thrust, out.thrust);
  for (int i = 0; i < 4; ++i) out.unallocated[i] = m.unallocated[i];
  return {};
}

// --- attitude_setpoint_t --------------------------------------------------------

void LcmCodec::encode(const TickStamp& st, const kestrel::AttitudeSetpoint& s, kestrel_lcm::attitude_setpoint_t& m) const {
  stamp(st, m);
  m.stamp = s.stamp;
  m.armed = s.armed;
  m.thrust = s.thrust;
  put(s.attitude, m.attitude);
  put(s.angular_velocity, m.angular_velocity);
  put(s.angular_acceleration, m.angular_acceleration);
  m.mode = s.mode == kestrel::AttitudeSetpointMode::kThrustVectorYaw ? 1 : 0;
  put(s.thrust_vector, m.thrust_vector);
  m.yaw = s.yaw;
  m.mocap_valid = s.mocap_valid;
  m.mocap_stamp = s.mocap_stamp;
  put(s.mocap_attitude, m.mocap_attitude);
}

Decoded LcmCodec::decode(const kestrel_lcm::attitude_setpoint_t& m, kestrel::AttitudeSetpoint& s) const {
  s.stamp = m.stamp;
  s.armed = m.armed;
  s.thrust = m.thrust;
  s.attitude = quat(m.attitude);
  s.angular_velocity = vec3(m.angular_velocity);
  s.angular_acceleration = vec3(m.angular_acceleration);
  s.mode = m.mode == 1 ? kestrel::AttitudeSetpointMode::kThrustVectorYaw : kestrel::AttitudeSetpointMode::kAttitudeThrust;
  s.thrust_vector = vec3(m.thrust_vector);
  s.yaw = m.yaw;
  s.mocap_valid = m.mocap_valid;
  s.mocap_stamp = m.mocap_stamp;
  s.mocap_attitude = quat(m.mocap_attitude);
  return {};
}

// --- state_estimate_t -----------------------------------------------------------

void LcmCodec::encode(const TickStamp& st, const kestrel::StateEstimate& e, kestrel_lcm::state_estimate_t& m) const {
  stamp(st, m);
  m.valid = e.valid;
  m.stamp = e.stamp;
  m.horizon = e.horizon;
  put(e.position, m.position);
  put(e.velocity, m.velocity);
  put(e.attitude, m.attitude);
  put(e.external_acceleration, m.external_acceleration);
  m.measured_valid = e.measured_valid;
  m.measured_stamp = e.measured_stamp;
  put(e.measured_attitude, m.measured_attitude);
}

Decoded LcmCodec::decode(const kestrel_lcm::state_estimate_t& m, kestrel::StateEstimate& e) const {
  e.valid = m.valid;
  e.stamp = m.stamp;
  e.horizon = m.horizon;
  e.position = vec3(m.position);
  e.velocity = vec3(m.velocity);
  e.attitude = quat(m.attitude);
  e.external_acceleration = vec3(m.external_acceleration);
  e.measured_valid = m.measured_valid;
  e.measured_stamp = m.measured_stamp;
  e.measured_attitude = quat(m.measured_attitude);
  return {};
}

}  // namespace kestrel_nodes
