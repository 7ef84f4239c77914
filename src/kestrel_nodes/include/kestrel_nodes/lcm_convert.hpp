// The LCM messages of the chain <-> the core library's loop messages. One
// definition per message so every node reads and writes the same fields.
#pragma once
#include "kestrel/common/loop_messages.hpp"
#include "kestrel_lcm/attitude_setpoint_t.hpp"
#include "kestrel_lcm/state_estimate_t.hpp"
#include "kestrel_nodes/convert.hpp"

namespace kestrel_nodes {

inline kestrel::AttitudeSetpoint fromLcm(const kestrel_lcm::attitude_setpoint_t& m) {
  kestrel::AttitudeSetpoint s;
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
  return s;
}

inline kestrel_lcm::attitude_setpoint_t toLcm(int64_t tick, double t, const kestrel::AttitudeSetpoint& s) {
  kestrel_lcm::attitude_setpoint_t m{};
  m.tick = tick;
  m.t = t;
  m.stamp = s.stamp;
  m.armed = s.armed;
  m.thrust = s.thrust;
  toArray(s.attitude, m.attitude);
  toArray(s.angular_velocity, m.angular_velocity);
  toArray(s.angular_acceleration, m.angular_acceleration);
  m.mode = s.mode == kestrel::AttitudeSetpointMode::kThrustVectorYaw ? 1 : 0;
  toArray(s.thrust_vector, m.thrust_vector);
  m.yaw = s.yaw;
  m.mocap_valid = s.mocap_valid;
  m.mocap_stamp = s.mocap_stamp;
  toArray(s.mocap_attitude, m.mocap_attitude);
  return m;
}

inline kestrel::StateEstimate fromLcm(const kestrel_lcm::state_estimate_t& m) {
  kestrel::StateEstimate e;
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
  return e;
}

inline kestrel_lcm::state_estimate_t toLcm(int64_t tick, double t, const kestrel::StateEstimate& e) {
  kestrel_lcm::state_estimate_t m{};
  m.tick = tick;
  m.t = t;
  m.valid = e.valid;
  m.stamp = e.stamp;
  m.horizon = e.horizon;
  toArray(e.position, m.position);
  toArray(e.velocity, m.velocity);
  toArray(e.attitude, m.attitude);
  toArray(e.external_acceleration, m.external_acceleration);
  m.measured_valid = e.measured_valid;
  m.measured_stamp = e.measured_stamp;
  toArray(e.measured_attitude, m.measured_attitude);
  return m;
}

}  // namespace kestrel_nodes
