#include "kestrel_nodes/lcm_codec.hpp"

#include <cmath>
#include <initializer_list>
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

Decoded refused(const char* field, std::string problem, Refusal why) { return Decoded{field, std::move(problem), why}; }

bool finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
bool finite(const std::vector<double>& v) { return finite(v.data(), static_cast<int>(v.size())); }

// Every message: a tick, a sim time and an origin stamp no sender makes
// negative, nor larger than any flight (LcmCodec::kMaxTick, kMaxTime: found
// by fuzzing, a first message of tick INT64_MAX overflowed the scheduler's
// next tick).
template <typename Lcm>
Decoded checkStamp(const Lcm& m) {
  if (m.tick < 0) return refused("tick", std::to_string(m.tick) + " is negative", Refusal::kOutOfRange);
  if (m.tick > LcmCodec::kMaxTick)
    return refused("tick", std::to_string(m.tick) + " is past the largest, " + std::to_string(LcmCodec::kMaxTick),
                   Refusal::kOutOfRange);
  if (!std::isfinite(m.t)) return refused("t", "not finite", Refusal::kNotFinite);
  if (m.t < 0.0) return refused("t", std::to_string(m.t) + " s is negative", Refusal::kOutOfRange);
  if (m.t > LcmCodec::kMaxTime)
    return refused("t", std::to_string(m.t) + " s is past the largest, " + std::to_string(LcmCodec::kMaxTime) + " s",
                   Refusal::kOutOfRange);
  if (m.origin_ns < 0) return refused("origin_ns", std::to_string(m.origin_ns) + " is negative", Refusal::kOutOfRange);
  return {};
}

// Finite values (n of them) in a field.
Decoded checkFinite(const char* field, const double* v, int n) {
  return finite(v, n) ? Decoded{} : refused(field, "not finite", Refusal::kNotFinite);
}
// A quaternion (w, x, y, z): finite and of unit norm within 1e-3 (senders
// compute unit quaternions; this catches garbage, not rounding).
Decoded checkQuaternion(const char* field, const double q[4]) {
  if (!finite(q, 4)) return refused(field, "not finite", Refusal::kNotFinite);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::fabs(norm - 1.0) > 1e-3)
    return refused(field, "norm " + std::to_string(norm) + ", a rotation has norm 1 (within 1e-3)", Refusal::kOutOfRange);
  return {};
}
// A per-rotor array: the vehicle's length, finite.
Decoded checkRotors(const char* field, const std::vector<double>& v, size_t rotors) {
  if (v.size() != rotors)
    return refused(field, std::to_string(v.size()) + " values, the vehicle has " + std::to_string(rotors) + " rotors",
                   Refusal::kCount);
  return finite(v) ? Decoded{} : refused(field, "not finite", Refusal::kNotFinite);
}

// The first refusal of a list of checks, in order.
Decoded first(std::initializer_list<Decoded> checks) {
  for (const Decoded& d : checks)
    if (!d.ok()) return d;
  return {};
}

// The shape of a type without per-rotor arrays: its encoded size (LCM's
// hash included, as in a datagram).
template <typename Lcm>
WireShape fixedShape() {
  return {Lcm{}.getEncodedSize(), -1, 0};
}
// A type with per-rotor arrays of n: LCM sizes it from its count field alone.
template <typename Lcm>
WireShape countedShape(size_t rotors, int count_offset) {
  Lcm m{};
  m.n = static_cast<int32_t>(rotors);
  return {m.getEncodedSize(), count_offset, m.n};
}

int32_t bigEndianInt32(const uint8_t* p) {
  return static_cast<int32_t>((static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
                              (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]));
}

}  // namespace

const char* toString(Refusal r) {
  switch (r) {
    case Refusal::kNone: return "none";
    case Refusal::kSize: return "size";
    case Refusal::kCount: return "count";
    case Refusal::kDecode: return "decode";
    case Refusal::kNotFinite: return "not_finite";
    case Refusal::kOutOfRange: return "out_of_range";
  }
  return "unknown";
}

Decoded WireShape::admit(const uint8_t* data, int bytes) const {
  if (size >= 0 && bytes != size)
    return refused("size", std::to_string(bytes) + " bytes, this type is " + std::to_string(size) + " for the vehicle",
                   Refusal::kSize);
  if (count_offset >= 0) {
    if (bytes < count_offset + 4) return refused("n", "missing", Refusal::kSize);
    const int32_t n = bigEndianInt32(data + count_offset);
    if (n != count)
      return refused("n", std::to_string(n) + " rotors, the vehicle has " + std::to_string(count), Refusal::kCount);
  }
  return {};
}

// --- wire shapes --------------------------------------------------------------
// The count offsets follow kestrel_lcm.lcm: the 8-byte type hash, tick (8),
// t (8), origin_ns (8), then n (rotor_thrust_setpoint_t: after the 1-byte
// `armed`). test_lcm_codec checks them against LCM's own encoding.

WireShape LcmCodec::shapeOf(const kestrel_lcm::imu_t*) const { return fixedShape<kestrel_lcm::imu_t>(); }
WireShape LcmCodec::shapeOf(const kestrel_lcm::mocap_t*) const { return fixedShape<kestrel_lcm::mocap_t>(); }
WireShape LcmCodec::shapeOf(const kestrel_lcm::attitude_setpoint_t*) const {
  return fixedShape<kestrel_lcm::attitude_setpoint_t>();
}
WireShape LcmCodec::shapeOf(const kestrel_lcm::state_estimate_t*) const {
  return fixedShape<kestrel_lcm::state_estimate_t>();
}
WireShape LcmCodec::shapeOf(const kestrel_lcm::rotor_feedback_t*) const {
  return countedShape<kestrel_lcm::rotor_feedback_t>(rotors_, 32);
}
WireShape LcmCodec::shapeOf(const kestrel_lcm::motor_command_t*) const {
  return countedShape<kestrel_lcm::motor_command_t>(rotors_, 32);
}
WireShape LcmCodec::shapeOf(const kestrel_lcm::rotor_thrust_setpoint_t*) const {
  return countedShape<kestrel_lcm::rotor_thrust_setpoint_t>(rotors_, 33);
}

// --- imu_t ------------------------------------------------------------------

void LcmCodec::encode(const TickStamp& st, const ImuMessage& m, kestrel_lcm::imu_t& o) const {
  stamp(st, o);
  put(m.reading.gyro, o.gyro);
  put(m.reading.specific_force, o.specific_force);
  put(m.truth.attitude, o.truth_attitude);
  put(m.truth.angular_velocity, o.truth_angular_velocity);
}

Decoded LcmCodec::decode(const kestrel_lcm::imu_t& m, ImuMessage& out) const {
  const Decoded d = first({checkStamp(m), checkFinite("gyro", m.gyro, 3), checkFinite("specific_force", m.specific_force, 3),
                           checkQuaternion("truth_attitude", m.truth_attitude),
                           checkFinite("truth_angular_velocity", m.truth_angular_velocity, 3)});
  if (!d.ok()) return d;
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
  Decoded d = checkStamp(m);
  if (d.ok() && m.has_measurement) {
    d = first({std::isfinite(m.stamp) ? Decoded{} : refused("stamp", "not finite", Refusal::kNotFinite),
               checkFinite("position", m.position, 3), checkQuaternion("attitude", m.attitude)});
  }
  if (!d.ok()) return d;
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
  const Decoded d = first({checkStamp(m), checkRotors("speed", m.speed, rotors_), checkRotors("power", m.power, rotors_)});
  if (!d.ok()) return d;
  take(m.speed, out.speed);
  take(m.power, out.power);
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
    return refused("n", std::to_string(m.n) + " rotors, the vehicle has " + std::to_string(rotors_), Refusal::kCount);
  const Decoded d = first({checkStamp(m), checkRotors("command", m.command, rotors_),
                           checkRotors("speed_setpoint", m.speed_setpoint, rotors_)});
  if (!d.ok()) return d;
  take(m.command, out.command);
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
  o.echo_valid = m.echo.valid;
  o.echo_stamp = m.echo.stamp;
}

namespace {
// The echoed issue stamp: finite; when valid, a time of the flight (not
// negative) and not after the tick that flies it (no setpoint is flown
// before it was issued: the uplink delay measured from it would be negative).
Decoded checkEcho(const kestrel_lcm::rotor_thrust_setpoint_t& m) {
  if (!std::isfinite(m.echo_stamp)) return refused("echo_stamp", "not finite", Refusal::kNotFinite);
  if (!m.echo_valid) return {};
  if (m.echo_stamp < 0.0) return refused("echo_stamp", std::to_string(m.echo_stamp) + " s is negative", Refusal::kOutOfRange);
  if (m.echo_stamp > m.t)
    return refused("echo_stamp", std::to_string(m.echo_stamp) + " s is after the tick that flies it, t = " + std::to_string(m.t) + " s",
                   Refusal::kOutOfRange);
  return {};
}
}  // namespace

Decoded LcmCodec::decode(const kestrel_lcm::rotor_thrust_setpoint_t& m, kestrel::RotorThrustSetpoint& out) const {
  const Decoded d = first({checkStamp(m), checkRotors("thrust", m.thrust, rotors_),
                           checkFinite("unallocated", m.unallocated, 4), checkEcho(m)});
  if (!d.ok()) return d;
  out.armed = m.armed;
  take(m.thrust, out.thrust);
  for (int i = 0; i < 4; ++i) out.unallocated[i] = m.unallocated[i];
  out.echo = kestrel::UplinkEcho{m.t, m.echo_valid != 0, m.echo_stamp};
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
  if (m.mode != 0 && m.mode != 1)
    return refused("mode", std::to_string(m.mode) + " is not a mode (0 attitude + thrust, 1 thrust vector + yaw)",
                   Refusal::kOutOfRange);
  const Decoded d =
      first({checkStamp(m), std::isfinite(m.stamp) ? Decoded{} : refused("stamp", "not finite", Refusal::kNotFinite),
             std::isfinite(m.thrust) ? Decoded{} : refused("thrust", "not finite", Refusal::kNotFinite),
             m.mode == 0 ? checkQuaternion("attitude", m.attitude) : checkFinite("attitude", m.attitude, 4),
             checkFinite("angular_velocity", m.angular_velocity, 3),
             checkFinite("angular_acceleration", m.angular_acceleration, 3),
             checkFinite("thrust_vector", m.thrust_vector, 3),
             std::isfinite(m.yaw) ? Decoded{} : refused("yaw", "not finite", Refusal::kNotFinite),
             std::isfinite(m.mocap_stamp) ? Decoded{} : refused("mocap_stamp", "not finite", Refusal::kNotFinite),
             m.mocap_valid ? checkQuaternion("mocap_attitude", m.mocap_attitude)
                           : checkFinite("mocap_attitude", m.mocap_attitude, 4)});
  if (!d.ok()) return d;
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
  Decoded d = checkStamp(m);
  if (d.ok() && m.valid)
    d = first({std::isfinite(m.stamp) ? Decoded{} : refused("stamp", "not finite", Refusal::kNotFinite),
               std::isfinite(m.horizon) ? Decoded{} : refused("horizon", "not finite", Refusal::kNotFinite),
               checkFinite("position", m.position, 3), checkFinite("velocity", m.velocity, 3),
               checkQuaternion("attitude", m.attitude), checkFinite("external_acceleration", m.external_acceleration, 3)});
  if (d.ok() && m.measured_valid)
    d = first({std::isfinite(m.measured_stamp) ? Decoded{} : refused("measured_stamp", "not finite", Refusal::kNotFinite),
               checkQuaternion("measured_attitude", m.measured_attitude)});
  if (!d.ok()) return d;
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
