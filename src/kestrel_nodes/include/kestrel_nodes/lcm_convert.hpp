// The LCM messages of the chain <-> the core library's loop messages. One
// definition per message so every node reads and writes the same fields.
#pragma once
#include "kestrel/loop_messages.hpp"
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
  return m;
}

}  // namespace kestrel_nodes
