// Every fast-loop message, LCM type <-> what the core computes with, in one
// place: one encode and one decode per message (kestrel_lcm.lcm), so every
// node reads and writes the same fields. tick, t and origin_ns travel
// beside the content (TickStamp, TickMessage); encode fills a message the
// node keeps (its vectors keep their storage: nothing allocates per tick); decode fills the content and says whether the
// message is accepted, naming the field it refuses (the nodes drop a refused
// message at the door: it never reaches a loop). Refused: a per-rotor array
// of another length than the vehicle's, any NaN or infinity, a negative
// tick, time or origin stamp, a tick or time past kMaxTick / kMaxTime, a quaternion off unit norm by more than 1e-3
// (where the message says it is valid), an unknown setpoint mode, an echoed
// setpoint stamp after the tick that flies it. Before
// that, the raw bytes must have the type's shape (WireShape).
//
// Values cross unchanged: in particular quaternions are not re-normalised
// (the sender computed them unit; re-normalising would change the last bits
// and break the tick-for-tick equality of the five-node and in-process
// chains).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>

#include "kestrel/common/loop_messages.hpp"
#include "kestrel/model/rigid_body.hpp"
#include "kestrel_lcm/attitude_setpoint_t.hpp"
#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_lcm/mocap_t.hpp"
#include "kestrel_lcm/motor_command_t.hpp"
#include "kestrel_lcm/rotor_feedback_t.hpp"
#include "kestrel_lcm/rotor_thrust_setpoint_t.hpp"
#include "kestrel_lcm/state_estimate_t.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"

namespace kestrel_nodes {

// Why a message was refused, for the per-link counters (refused_<link>_<reason>).
enum class Refusal {
  kNone,
  kSize,        // the datagram is not this type's size for the vehicle
  kCount,       // a per-rotor array count is not the vehicle's rotor count
  kDecode,      // LCM could not decode it (another type, truncated)
  kNotFinite,   // a NaN or an infinity
  kOutOfRange,  // a value no sender produces (negative tick, non-unit quaternion, unknown mode)
};
constexpr int kRefusalReasons = 6;
const char* toString(Refusal r);

// The outcome of one decode: accepted, or the field refused and why.
struct Decoded {
  std::string field;    // empty when accepted
  std::string problem;  // e.g. "3 values, the vehicle has 4 rotors"
  Refusal reason{Refusal::kNone};
  bool ok() const { return field.empty(); }
  std::string what() const { return field + ": " + problem; }
};

// What a datagram of an LCM type must look like for this vehicle before
// LCM's generated decode may see it: its exact size in bytes and, for the
// types with per-rotor arrays, the big-endian int32 count at count_offset
// equal to the rotor count. LCM's decode resizes its vectors to whatever
// count the bytes say (a negative one throws std::length_error, a large one
// allocates gigabytes), so that is checked on the raw bytes first.
struct WireShape {
  int size{-1};          // -1: any
  int count_offset{-1};  // -1: no per-rotor array
  int32_t count{0};
  // Refusal::kNone, or why the bytes do not fit.
  Decoded admit(const uint8_t* data, int bytes) const;
};

// The door every received message goes through before its codec decode:
// the bytes' shape first (LCM's decode would resize to any count they
// claim), then LCM's generated decode (which refuses another type's hash or
// a truncated message, and must not throw out of the loop). Fills msg;
// Refusal::kNone when it decoded.
template <typename Lcm>
Decoded admitAndDecode(const WireShape& shape, const uint8_t* data, int size, Lcm& msg) {
  Decoded fits = shape.admit(data, size);
  if (!fits.ok()) return fits;
  int decoded = -1;
  try {
    decoded = msg.decode(data, 0, size);
  } catch (const std::exception&) {
    decoded = -1;
  }
  if (decoded < 0) return Decoded{"bytes", "LCM cannot decode them as this type", Refusal::kDecode};
  return Decoded{};
}

// The contents of the messages the core has no single struct for.
// imu_t: the onboard IMU, and the simulator's truth for the estimator's
// `truth` source (attitude and body rate only; comparison runs).
struct ImuMessage {
  kestrel::ImuReading reading;
  kestrel::RigidBodyState truth;
};
// mocap_t: the motion-capture sample released at this tick, if any.
using MocapMessage = std::optional<kestrel::PoseMeasurement>;
// rotor_feedback_t: measured rotor speeds [rad/s] and electrical power [W].
struct RotorFeedback {
  Eigen::VectorXd speed;
  Eigen::VectorXd power;
};
// motor_command_t: per-rotor motor commands and the speed setpoints behind them.
struct MotorCommand {
  Eigen::VectorXd command;
  Eigen::VectorXd speed_setpoint;  // [rad/s], telemetry
};

class LcmCodec {
 public:
  // rotors: how many the vehicle has (per-rotor fields are checked against it).
  explicit LcmCodec(size_t rotors) : rotors_(rotors) {}
  // The largest tick and sim time a message may carry: 2^40 ticks (35 years
  // at 1 kHz), 1e9 s. Beyond them tick + 1 and the like could overflow.
  static constexpr int64_t kMaxTick = int64_t{1} << 40;
  static constexpr double kMaxTime = 1e9;
  size_t rotors() const { return rotors_; }

  // The wire shape of each message type for this vehicle (see WireShape).
  template <typename Lcm>
  WireShape shape() const {
    return shapeOf(static_cast<const Lcm*>(nullptr));
  }

  // simulator -> attitude controller, predictor (telemetry)
  void encode(const TickStamp& s, const ImuMessage& m, kestrel_lcm::imu_t& out) const;
  Decoded decode(const kestrel_lcm::imu_t& m, ImuMessage& out) const;

  // simulator -> predictor; one a tick, with or without a sample
  void encode(const TickStamp& s, const MocapMessage& m, kestrel_lcm::mocap_t& out) const;
  Decoded decode(const kestrel_lcm::mocap_t& m, MocapMessage& out) const;

  // simulator -> ESC.
  void encode(const TickStamp& s, const RotorFeedback& m, kestrel_lcm::rotor_feedback_t& out) const;
  Decoded decode(const kestrel_lcm::rotor_feedback_t& m, RotorFeedback& out) const;

  // ESC -> simulator. Refused: another rotor count, a non-finite command.
  void encode(const TickStamp& s, const MotorCommand& m, kestrel_lcm::motor_command_t& out) const;
  Decoded decode(const kestrel_lcm::motor_command_t& m, MotorCommand& out) const;

  // attitude controller -> ESC
  void encode(const TickStamp& s, const kestrel::RotorThrustSetpoint& m, kestrel_lcm::rotor_thrust_setpoint_t& out) const;
  Decoded decode(const kestrel_lcm::rotor_thrust_setpoint_t& m, kestrel::RotorThrustSetpoint& out) const;

  // position controller -> attitude controller (uplink), predictor
  void encode(const TickStamp& s, const kestrel::AttitudeSetpoint& m, kestrel_lcm::attitude_setpoint_t& out) const;
  Decoded decode(const kestrel_lcm::attitude_setpoint_t& m, kestrel::AttitudeSetpoint& out) const;

  // predictor -> position controller
  void encode(const TickStamp& s, const kestrel::StateEstimate& m, kestrel_lcm::state_estimate_t& out) const;
  Decoded decode(const kestrel_lcm::state_estimate_t& m, kestrel::StateEstimate& out) const;

 private:
  WireShape shapeOf(const kestrel_lcm::imu_t*) const;
  WireShape shapeOf(const kestrel_lcm::mocap_t*) const;
  WireShape shapeOf(const kestrel_lcm::rotor_feedback_t*) const;
  WireShape shapeOf(const kestrel_lcm::motor_command_t*) const;
  WireShape shapeOf(const kestrel_lcm::rotor_thrust_setpoint_t*) const;
  WireShape shapeOf(const kestrel_lcm::attitude_setpoint_t*) const;
  WireShape shapeOf(const kestrel_lcm::state_estimate_t*) const;
  size_t rotors_;
};

}  // namespace kestrel_nodes
