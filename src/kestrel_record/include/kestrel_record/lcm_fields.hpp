// The fields of every fast-path message (src/kestrel_lcm/lcm/kestrel_lcm.lcm)
// in their declaration order, for a visitor: LCM's generated C++ has no
// reflection, so each struct is listed here once, and the converter's CSV
// columns (log_to_csv.hpp) come from these lists. test_lcm_log_conversion
// checks every list against the .lcm file, so a field added there and not
// here fails the test rather than going missing from the CSV.
//
// A visitor has:
//   number(name, value)          int8/int32/int64 or double scalar
//   flag(name, value)            an LCM boolean (int8_t in C++): 0 or 1
//   numbers(name, pointer, n)    an array, fixed ([3]) or sized by a field ([n])
#pragma once
#include <cstddef>

#include "kestrel_lcm/attitude_setpoint_t.hpp"
#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_lcm/mocap_t.hpp"
#include "kestrel_lcm/motor_command_t.hpp"
#include "kestrel_lcm/rotor_feedback_t.hpp"
#include "kestrel_lcm/rotor_thrust_setpoint_t.hpp"
#include "kestrel_lcm/state_estimate_t.hpp"

namespace kestrel_record {

template <typename V>
void visitFields(const kestrel_lcm::imu_t& m, V& v) {
  v.number("tick", m.tick);
  v.number("t", m.t);
  v.number("origin_ns", m.origin_ns);
  v.numbers("gyro", m.gyro, 3);
  v.numbers("specific_force", m.specific_force, 3);
  v.numbers("truth_attitude", m.truth_attitude, 4);
  v.numbers("truth_angular_velocity", m.truth_angular_velocity, 3);
}

template <typename V>
void visitFields(const kestrel_lcm::mocap_t& m, V& v) {
  v.number("tick", m.tick);
  v.number("t", m.t);
  v.number("origin_ns", m.origin_ns);
  v.flag("has_measurement", m.has_measurement);
  v.number("stamp", m.stamp);
  v.numbers("position", m.position, 3);
  v.numbers("attitude", m.attitude, 4);
}

template <typename V>
void visitFields(const kestrel_lcm::rotor_feedback_t& m, V& v) {
  v.number("tick", m.tick);
  v.number("t", m.t);
  v.number("origin_ns", m.origin_ns);
  v.number("n", m.n);
  v.numbers("speed", m.speed.data(), m.speed.size());
  v.numbers("power", m.power.data(), m.power.size());
}

template <typename V>
void visitFields(const kestrel_lcm::state_estimate_t& m, V& v) {
  v.number("tick", m.tick);
  v.number("t", m.t);
  v.number("origin_ns", m.origin_ns);
  v.flag("valid", m.valid);
  v.number("stamp", m.stamp);
  v.number("horizon", m.horizon);
  v.numbers("position", m.position, 3);
  v.numbers("velocity", m.velocity, 3);
  v.numbers("attitude", m.attitude, 4);
  v.numbers("external_acceleration", m.external_acceleration, 3);
  v.flag("measured_valid", m.measured_valid);
  v.number("measured_stamp", m.measured_stamp);
  v.numbers("measured_attitude", m.measured_attitude, 4);
}

template <typename V>
void visitFields(const kestrel_lcm::attitude_setpoint_t& m, V& v) {
  v.number("tick", m.tick);
  v.number("t", m.t);
  v.number("origin_ns", m.origin_ns);
  v.number("stamp", m.stamp);
  v.flag("armed", m.armed);
  v.number("thrust", m.thrust);
  v.numbers("attitude", m.attitude, 4);
  v.numbers("angular_velocity", m.angular_velocity, 3);
  v.numbers("angular_acceleration", m.angular_acceleration, 3);
  v.number("mode", m.mode);
  v.numbers("thrust_vector", m.thrust_vector, 3);
  v.number("yaw", m.yaw);
  v.flag("mocap_valid", m.mocap_valid);
  v.number("mocap_stamp", m.mocap_stamp);
  v.numbers("mocap_attitude", m.mocap_attitude, 4);
}

template <typename V>
void visitFields(const kestrel_lcm::rotor_thrust_setpoint_t& m, V& v) {
  v.number("tick", m.tick);
  v.number("t", m.t);
  v.number("origin_ns", m.origin_ns);
  v.flag("armed", m.armed);
  v.number("n", m.n);
  v.numbers("thrust", m.thrust.data(), m.thrust.size());
  v.numbers("unallocated", m.unallocated, 4);
  v.flag("echo_valid", m.echo_valid);
  v.number("echo_stamp", m.echo_stamp);
}

template <typename V>
void visitFields(const kestrel_lcm::motor_command_t& m, V& v) {
  v.number("tick", m.tick);
  v.number("t", m.t);
  v.number("origin_ns", m.origin_ns);
  v.number("n", m.n);
  v.numbers("command", m.command.data(), m.command.size());
  v.numbers("speed_setpoint", m.speed_setpoint.data(), m.speed_setpoint.size());
}

}  // namespace kestrel_record
