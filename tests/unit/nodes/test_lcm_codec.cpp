// The LCM codec (kestrel_nodes/lcm_codec.hpp): every message decodes to
// exactly what was encoded (bit for bit: the five-node chain must give the
// in-process chain's numbers), tick and time travel along, and a refused
// message names its field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "kestrel_nodes/lcm_codec.hpp"

using kestrel_nodes::Decoded;
using kestrel_nodes::LcmCodec;
using kestrel_nodes::TickStamp;

namespace {

// A message encoded fresh (the nodes encode into one they keep).
template <typename Lcm, typename T>
Lcm encoded(const LcmCodec& c, const T& in, const TickStamp& s = TickStamp{0, 0.0, 0, 0}) {
  Lcm m{};
  c.encode(s, in, m);
  return m;
}

// Encoded, put through LCM's own byte encoding, decoded.
template <typename Lcm, typename T>
Decoded roundTrip(const LcmCodec& c, const T& in, T& out, int64_t tick = 17, double t = 0.017) {
  Lcm m = encoded<Lcm>(c, in, TickStamp{tick, t, 123456789, 0});
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  Lcm back;
  back.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
  EXPECT_EQ(back.tick, tick);
  EXPECT_EQ(back.t, t);
  EXPECT_EQ(back.origin_ns, 123456789) << "the sample's origin stamp travels with every message";
  return c.decode(back, out);
}

// A unit quaternion whose components are not round numbers.
Eigen::Quaterniond someAttitude() { return Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())); }

}  // namespace

TEST(LcmCodec, AttitudeSetpointRoundTripsExactly) {
  const LcmCodec c(4);
  kestrel::AttitudeSetpoint in;
  in.stamp = 1.234;
  in.armed = true;
  in.thrust = 3.3;
  in.attitude = someAttitude();
  in.angular_velocity = {0.1, -0.2, 0.3};
  in.angular_acceleration = {1.0 / 3.0, 2.0, -4.0};
  in.mode = kestrel::AttitudeSetpointMode::kThrustVectorYaw;
  in.thrust_vector = {0.5, -0.25, 3.2};
  in.yaw = 0.9;
  in.mocap_valid = true;
  in.mocap_stamp = 1.2;
  in.mocap_attitude = someAttitude().conjugate();
  kestrel::AttitudeSetpoint out;
  ASSERT_TRUE((roundTrip<kestrel_lcm::attitude_setpoint_t>(c, in, out).ok()));
  EXPECT_EQ(out.stamp, in.stamp);
  EXPECT_EQ(out.armed, in.armed);
  EXPECT_EQ(out.thrust, in.thrust);
  EXPECT_EQ(out.attitude.coeffs(), in.attitude.coeffs()) << "not re-normalised";
  EXPECT_EQ(out.angular_velocity, in.angular_velocity);
  EXPECT_EQ(out.angular_acceleration, in.angular_acceleration);
  EXPECT_EQ(out.mode, in.mode);
  EXPECT_EQ(out.thrust_vector, in.thrust_vector);
  EXPECT_EQ(out.yaw, in.yaw);
  EXPECT_EQ(out.mocap_valid, in.mocap_valid);
  EXPECT_EQ(out.mocap_stamp, in.mocap_stamp);
  EXPECT_EQ(out.mocap_attitude.coeffs(), in.mocap_attitude.coeffs());
}

TEST(LcmCodec, StateEstimateRoundTripsExactly) {
  const LcmCodec c(4);
  kestrel::StateEstimate in;
  in.valid = true;
  in.stamp = 2.5;
  in.horizon = 0.015;
  in.position = {1.0 / 7.0, 2.0, 3.0};
  in.velocity = {-0.1, 0.2, -0.3};
  in.attitude = someAttitude();
  in.external_acceleration = {0.01, 0.02, -0.03};
  in.measured_valid = true;
  in.measured_stamp = 2.49;
  in.measured_attitude = someAttitude().inverse();
  kestrel::StateEstimate out;
  ASSERT_TRUE((roundTrip<kestrel_lcm::state_estimate_t>(c, in, out).ok()));
  EXPECT_EQ(out.valid, in.valid);
  EXPECT_EQ(out.stamp, in.stamp);
  EXPECT_EQ(out.horizon, in.horizon);
  EXPECT_EQ(out.position, in.position);
  EXPECT_EQ(out.velocity, in.velocity);
  EXPECT_EQ(out.attitude.coeffs(), in.attitude.coeffs());
  EXPECT_EQ(out.external_acceleration, in.external_acceleration);
  EXPECT_EQ(out.measured_valid, in.measured_valid);
  EXPECT_EQ(out.measured_stamp, in.measured_stamp);
  EXPECT_EQ(out.measured_attitude.coeffs(), in.measured_attitude.coeffs());
}

TEST(LcmCodec, ImuMocapAndRotorMessagesRoundTripExactly) {
  const LcmCodec c(4);
  kestrel_nodes::ImuMessage imu, imu_out;
  imu.reading.gyro = {0.1, 0.2, 1.0 / 3.0};
  imu.reading.specific_force = {0.0, -0.1, 9.81};
  imu.truth.attitude = someAttitude();
  imu.truth.angular_velocity = {0.11, 0.22, 0.33};
  ASSERT_TRUE((roundTrip<kestrel_lcm::imu_t>(c, imu, imu_out).ok()));
  EXPECT_EQ(imu_out.reading.gyro, imu.reading.gyro);
  EXPECT_EQ(imu_out.reading.specific_force, imu.reading.specific_force);
  EXPECT_EQ(imu_out.truth.attitude.coeffs(), imu.truth.attitude.coeffs());
  EXPECT_EQ(imu_out.truth.angular_velocity, imu.truth.angular_velocity);

  kestrel_nodes::MocapMessage none, none_out = kestrel::PoseMeasurement{};
  ASSERT_TRUE((roundTrip<kestrel_lcm::mocap_t>(c, none, none_out).ok()));
  EXPECT_FALSE(none_out.has_value());
  kestrel_nodes::MocapMessage pose = kestrel::PoseMeasurement{0.99, {1.0, 2.0, 1.0 / 3.0}, someAttitude()}, pose_out;
  ASSERT_TRUE((roundTrip<kestrel_lcm::mocap_t>(c, pose, pose_out).ok()));
  ASSERT_TRUE(pose_out.has_value());
  EXPECT_EQ(pose_out->stamp, pose->stamp);
  EXPECT_EQ(pose_out->position, pose->position);
  EXPECT_EQ(pose_out->attitude.coeffs(), pose->attitude.coeffs());

  kestrel_nodes::RotorFeedback fb{Eigen::Vector4d(100, 200, 300, 1.0 / 3.0), Eigen::Vector4d(1, 2, 3, 4)}, fb_out;
  ASSERT_TRUE((roundTrip<kestrel_lcm::rotor_feedback_t>(c, fb, fb_out).ok()));
  EXPECT_EQ(fb_out.speed, fb.speed);
  EXPECT_EQ(fb_out.power, fb.power);

  kestrel::RotorThrustSetpoint th, th_out;
  th.armed = true;
  th.thrust = Eigen::Vector4d(0.8, 0.81, 0.82, 1.0 / 3.0);
  th.unallocated = Eigen::Vector4d(0.0, 0.01, -0.02, 0.03);
  th.echo = kestrel::UplinkEcho{0.017, true, 0.017 - 1.0 / 300.0};
  ASSERT_TRUE((roundTrip<kestrel_lcm::rotor_thrust_setpoint_t>(c, th, th_out).ok()));
  EXPECT_EQ(th_out.armed, th.armed);
  EXPECT_EQ(th_out.thrust, th.thrust);
  EXPECT_EQ(th_out.unallocated, th.unallocated);
  EXPECT_EQ(th_out.echo.valid, true);
  EXPECT_EQ(th_out.echo.stamp, th.echo.stamp);
  EXPECT_EQ(th_out.echo.t, 0.017) << "the echo was flown at the message's tick";

  kestrel_nodes::MotorCommand mc{Eigen::Vector4d(50, 60, 70, 80.5), Eigen::Vector4d(150, 160, 170, 180)}, mc_out;
  ASSERT_TRUE((roundTrip<kestrel_lcm::motor_command_t>(c, mc, mc_out).ok()));
  EXPECT_EQ(mc_out.command, mc.command);
  EXPECT_EQ(mc_out.speed_setpoint, mc.speed_setpoint);
}

TEST(LcmCodec, RefusesAMotorCommandForAnotherRotorCountOrNotFiniteNamingTheField) {
  const LcmCodec c(4);
  kestrel_nodes::MotorCommand out;
  kestrel_nodes::MotorCommand three{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)};
  Decoded d = c.decode(encoded<kestrel_lcm::motor_command_t>(c, three), out);
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.field, "n");
  EXPECT_NE(d.what().find("the vehicle has 4"), std::string::npos) << d.what();
  kestrel_nodes::MotorCommand nan{Eigen::Vector4d(1, std::nan(""), 3, 4), Eigen::Vector4d::Zero()};
  d = c.decode(encoded<kestrel_lcm::motor_command_t>(c, nan), out);
  EXPECT_EQ(d.field, "command");
  kestrel_nodes::MotorCommand inf{Eigen::Vector4d(1, 2, std::numeric_limits<double>::infinity(), 4), Eigen::Vector4d::Zero()};
  EXPECT_EQ(c.decode(encoded<kestrel_lcm::motor_command_t>(c, inf), out).field, "command");
}

TEST(LcmCodec, RefusesAFeedbackOrAThrustSetpointOfAnotherLength) {
  const LcmCodec c(4);
  kestrel_nodes::RotorFeedback three{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)}, out;
  const Decoded d = c.decode(encoded<kestrel_lcm::rotor_feedback_t>(c, three), out);
  EXPECT_EQ(d.field, "speed");
  EXPECT_EQ(d.reason, kestrel_nodes::Refusal::kCount);
  EXPECT_NE(d.what().find("3 values, the vehicle has 4 rotors"), std::string::npos) << d.what();
  kestrel::RotorThrustSetpoint five, th_out;
  five.thrust = Eigen::VectorXd::Ones(5);
  EXPECT_EQ(c.decode(encoded<kestrel_lcm::rotor_thrust_setpoint_t>(c, five), th_out).field, "thrust");
}

// The LCM bytes of a message (as a datagram carries them after LCM's header).
template <typename Lcm>
std::vector<uint8_t> bytesOf(const Lcm& m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}
void putBigEndian(std::vector<uint8_t>& b, int offset, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) b[static_cast<size_t>(offset + i)] = static_cast<uint8_t>(u >> (24 - 8 * i));
}

// The shapes the bus checks before LCM's decode match LCM's own encoding of
// a message for the vehicle: the size, and the rotor count where it says.
template <typename Lcm, typename T>
void expectShapeOf(const LcmCodec& c, const T& content, bool counted) {
  const std::vector<uint8_t> b = bytesOf(encoded<Lcm>(c, content));
  const kestrel_nodes::WireShape s = c.shape<Lcm>();
  EXPECT_EQ(s.size, static_cast<int>(b.size())) << Lcm::getTypeName();
  EXPECT_TRUE(s.admit(b.data(), static_cast<int>(b.size())).ok()) << Lcm::getTypeName();
  EXPECT_EQ(s.count_offset >= 0, counted) << Lcm::getTypeName();
}
// ... and the count sits where the shape reads it: patched there, LCM's
// decode reads the patched count (a smaller one still decodes).
template <typename Lcm, typename T>
void expectCountAtItsOffset(const LcmCodec& c, const T& content) {
  std::vector<uint8_t> b = bytesOf(encoded<Lcm>(c, content));
  const kestrel_nodes::WireShape s = c.shape<Lcm>();
  ASSERT_GE(s.count_offset, 0);
  putBigEndian(b, s.count_offset, 3);
  Lcm probe;
  ASSERT_GE(probe.decode(b.data(), 0, static_cast<int>(b.size())), 0) << Lcm::getTypeName();
  EXPECT_EQ(probe.n, 3) << Lcm::getTypeName() << ": the count is not at offset " << s.count_offset;
}

TEST(LcmCodec, WireShapesAreLcmsEncodingForTheVehicle) {
  const LcmCodec c(4);
  expectShapeOf<kestrel_lcm::imu_t>(c, kestrel_nodes::ImuMessage{}, false);
  expectShapeOf<kestrel_lcm::mocap_t>(c, kestrel_nodes::MocapMessage{}, false);
  expectShapeOf<kestrel_lcm::attitude_setpoint_t>(c, kestrel::AttitudeSetpoint{}, false);
  expectShapeOf<kestrel_lcm::state_estimate_t>(c, kestrel::StateEstimate{}, false);
  expectShapeOf<kestrel_lcm::rotor_feedback_t>(
      c, kestrel_nodes::RotorFeedback{Eigen::Vector4d::Ones(), Eigen::Vector4d::Ones()}, true);
  expectShapeOf<kestrel_lcm::motor_command_t>(
      c, kestrel_nodes::MotorCommand{Eigen::Vector4d::Ones(), Eigen::Vector4d::Ones()}, true);
  kestrel::RotorThrustSetpoint th;
  th.thrust = Eigen::Vector4d::Ones();
  expectShapeOf<kestrel_lcm::rotor_thrust_setpoint_t>(c, th, true);
  expectCountAtItsOffset<kestrel_lcm::rotor_feedback_t>(
      c, kestrel_nodes::RotorFeedback{Eigen::Vector4d::Ones(), Eigen::Vector4d::Ones()});
  expectCountAtItsOffset<kestrel_lcm::motor_command_t>(
      c, kestrel_nodes::MotorCommand{Eigen::Vector4d::Ones(), Eigen::Vector4d::Ones()});
  expectCountAtItsOffset<kestrel_lcm::rotor_thrust_setpoint_t>(c, th);
}

// A message with LCM's right fingerprint but a negative or huge rotor count
// made LCM's decode throw std::length_error (or allocate gigabytes) in the
// node's loop: the shape refuses it on the raw bytes, naming the count.
TEST(LcmCodec, TheWireShapeRefusesAnyOtherRotorCountBeforeLcmDecodes) {
  const LcmCodec c(4);
  const std::vector<uint8_t> good = bytesOf(
      encoded<kestrel_lcm::rotor_feedback_t>(c, kestrel_nodes::RotorFeedback{Eigen::Vector4d::Ones(), Eigen::Vector4d::Ones()}));
  const kestrel_nodes::WireShape s = c.shape<kestrel_lcm::rotor_feedback_t>();
  for (int32_t n : {-1, -7, 0, 3, 5, 1 << 30, std::numeric_limits<int32_t>::min()}) {
    std::vector<uint8_t> bad = good;
    putBigEndian(bad, s.count_offset, n);
    const Decoded d = s.admit(bad.data(), static_cast<int>(bad.size()));
    EXPECT_EQ(d.reason, kestrel_nodes::Refusal::kCount) << "n = " << n;
    EXPECT_EQ(d.field, "n");
    EXPECT_NE(d.what().find("the vehicle has 4"), std::string::npos) << d.what();
  }
  const std::vector<uint8_t> three = bytesOf(
      encoded<kestrel_lcm::rotor_feedback_t>(c, kestrel_nodes::RotorFeedback{Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones()}));
  const Decoded d = s.admit(three.data(), static_cast<int>(three.size()));
  EXPECT_EQ(d.reason, kestrel_nodes::Refusal::kSize) << d.what();
  EXPECT_NE(d.what().find("bytes"), std::string::npos) << d.what();
  EXPECT_EQ(s.admit(good.data(), 10).reason, kestrel_nodes::Refusal::kSize) << "a truncated datagram";
}

// Every float field of every message: a NaN or an infinity is refused,
// naming the field.
template <typename Lcm, typename T, typename Poke>
void expectNonFiniteRefused(const LcmCodec& c, const T& content, const char* field, Poke poke) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    Lcm m = encoded<Lcm>(c, content, TickStamp{5, 0.005, 1, 0});
    poke(m, bad);
    T out;
    const Decoded d = c.decode(m, out);
    EXPECT_EQ(d.field, field) << Lcm::getTypeName() << " with " << bad << " in " << field << ": got '" << d.what() << "'";
    EXPECT_EQ(d.reason, kestrel_nodes::Refusal::kNotFinite) << Lcm::getTypeName() << "." << field;
  }
}

TEST(LcmCodec, RefusesANonFiniteValueInAnyFieldNamingIt) {
  const LcmCodec c(4);
  using kestrel_lcm::imu_t;
  const kestrel_nodes::ImuMessage imu;
  expectNonFiniteRefused<imu_t>(c, imu, "t", [](imu_t& m, double v) { m.t = v; });
  expectNonFiniteRefused<imu_t>(c, imu, "gyro", [](imu_t& m, double v) { m.gyro[1] = v; });
  expectNonFiniteRefused<imu_t>(c, imu, "specific_force", [](imu_t& m, double v) { m.specific_force[2] = v; });
  expectNonFiniteRefused<imu_t>(c, imu, "truth_attitude", [](imu_t& m, double v) { m.truth_attitude[0] = v; });
  expectNonFiniteRefused<imu_t>(c, imu, "truth_angular_velocity", [](imu_t& m, double v) { m.truth_angular_velocity[0] = v; });
  using kestrel_lcm::mocap_t;
  const kestrel_nodes::MocapMessage pose = kestrel::PoseMeasurement{0.1, {1, 2, 3}, someAttitude()};
  expectNonFiniteRefused<mocap_t>(c, pose, "stamp", [](mocap_t& m, double v) { m.stamp = v; });
  expectNonFiniteRefused<mocap_t>(c, pose, "position", [](mocap_t& m, double v) { m.position[2] = v; });
  expectNonFiniteRefused<mocap_t>(c, pose, "attitude", [](mocap_t& m, double v) { m.attitude[3] = v; });
  using kestrel_lcm::rotor_feedback_t;
  const kestrel_nodes::RotorFeedback fb{Eigen::Vector4d::Ones(), Eigen::Vector4d::Ones()};
  expectNonFiniteRefused<rotor_feedback_t>(c, fb, "speed", [](rotor_feedback_t& m, double v) { m.speed[3] = v; });
  expectNonFiniteRefused<rotor_feedback_t>(c, fb, "power", [](rotor_feedback_t& m, double v) { m.power[0] = v; });
  using kestrel_lcm::motor_command_t;
  const kestrel_nodes::MotorCommand mc{Eigen::Vector4d::Ones(), Eigen::Vector4d::Ones()};
  expectNonFiniteRefused<motor_command_t>(c, mc, "command", [](motor_command_t& m, double v) { m.command[1] = v; });
  expectNonFiniteRefused<motor_command_t>(c, mc, "speed_setpoint",
                                          [](motor_command_t& m, double v) { m.speed_setpoint[2] = v; });
  using kestrel_lcm::rotor_thrust_setpoint_t;
  kestrel::RotorThrustSetpoint th;
  th.thrust = Eigen::Vector4d::Ones();
  expectNonFiniteRefused<rotor_thrust_setpoint_t>(c, th, "thrust", [](rotor_thrust_setpoint_t& m, double v) { m.thrust[0] = v; });
  expectNonFiniteRefused<rotor_thrust_setpoint_t>(c, th, "unallocated",
                                                  [](rotor_thrust_setpoint_t& m, double v) { m.unallocated[3] = v; });
  expectNonFiniteRefused<rotor_thrust_setpoint_t>(c, th, "echo_stamp",
                                                  [](rotor_thrust_setpoint_t& m, double v) { m.echo_stamp = v; });
  using kestrel_lcm::attitude_setpoint_t;
  kestrel::AttitudeSetpoint sp;
  sp.mocap_valid = true;
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "stamp", [](attitude_setpoint_t& m, double v) { m.stamp = v; });
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "thrust", [](attitude_setpoint_t& m, double v) { m.thrust = v; });
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "attitude", [](attitude_setpoint_t& m, double v) { m.attitude[2] = v; });
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "angular_velocity",
                                              [](attitude_setpoint_t& m, double v) { m.angular_velocity[0] = v; });
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "angular_acceleration",
                                              [](attitude_setpoint_t& m, double v) { m.angular_acceleration[1] = v; });
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "thrust_vector",
                                              [](attitude_setpoint_t& m, double v) { m.thrust_vector[2] = v; });
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "yaw", [](attitude_setpoint_t& m, double v) { m.yaw = v; });
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "mocap_stamp", [](attitude_setpoint_t& m, double v) { m.mocap_stamp = v; });
  expectNonFiniteRefused<attitude_setpoint_t>(c, sp, "mocap_attitude",
                                              [](attitude_setpoint_t& m, double v) { m.mocap_attitude[1] = v; });
  using kestrel_lcm::state_estimate_t;
  kestrel::StateEstimate e;
  e.valid = true;
  e.measured_valid = true;
  expectNonFiniteRefused<state_estimate_t>(c, e, "stamp", [](state_estimate_t& m, double v) { m.stamp = v; });
  expectNonFiniteRefused<state_estimate_t>(c, e, "horizon", [](state_estimate_t& m, double v) { m.horizon = v; });
  expectNonFiniteRefused<state_estimate_t>(c, e, "position", [](state_estimate_t& m, double v) { m.position[0] = v; });
  expectNonFiniteRefused<state_estimate_t>(c, e, "velocity", [](state_estimate_t& m, double v) { m.velocity[1] = v; });
  expectNonFiniteRefused<state_estimate_t>(c, e, "attitude", [](state_estimate_t& m, double v) { m.attitude[0] = v; });
  expectNonFiniteRefused<state_estimate_t>(c, e, "external_acceleration",
                                           [](state_estimate_t& m, double v) { m.external_acceleration[2] = v; });
  expectNonFiniteRefused<state_estimate_t>(c, e, "measured_stamp", [](state_estimate_t& m, double v) { m.measured_stamp = v; });
  expectNonFiniteRefused<state_estimate_t>(c, e, "measured_attitude",
                                           [](state_estimate_t& m, double v) { m.measured_attitude[3] = v; });
}

TEST(LcmCodec, RefusesWhatNoSenderProducesNamingTheField) {
  const LcmCodec c(4);
  kestrel_nodes::ImuMessage imu, imu_out;
  kestrel_lcm::imu_t m = encoded<kestrel_lcm::imu_t>(c, imu, TickStamp{-3, 0.0, 0, 0});
  EXPECT_EQ(c.decode(m, imu_out).field, "tick");
  m = encoded<kestrel_lcm::imu_t>(c, imu, TickStamp{3, -0.5, 0, 0});
  EXPECT_EQ(c.decode(m, imu_out).field, "t");
  m = encoded<kestrel_lcm::imu_t>(c, imu, TickStamp{3, 0.003, -1, 0});
  EXPECT_EQ(c.decode(m, imu_out).field, "origin_ns");
  // Found by fuzzing: a first message of tick INT64_MAX overflowed the scheduler.
  m = encoded<kestrel_lcm::imu_t>(c, imu, TickStamp{std::numeric_limits<int64_t>::max(), 0.0, 0, 0});
  EXPECT_EQ(c.decode(m, imu_out).field, "tick");
  EXPECT_NE(c.decode(m, imu_out).what().find("past the largest"), std::string::npos) << c.decode(m, imu_out).what();
  m = encoded<kestrel_lcm::imu_t>(c, imu, TickStamp{LcmCodec::kMaxTick, 0.0, 0, 0});
  EXPECT_TRUE(c.decode(m, imu_out).ok()) << "the largest tick itself is accepted";
  m = encoded<kestrel_lcm::imu_t>(c, imu, TickStamp{3, 1e300, 0, 0});
  EXPECT_EQ(c.decode(m, imu_out).field, "t");
  m = encoded<kestrel_lcm::imu_t>(c, imu);
  m.truth_attitude[0] = 0.5;  // |q| = 0.5
  const Decoded d = c.decode(m, imu_out);
  EXPECT_EQ(d.field, "truth_attitude");
  EXPECT_EQ(d.reason, kestrel_nodes::Refusal::kOutOfRange);
  EXPECT_NE(d.what().find("norm 0.5"), std::string::npos) << d.what();

  kestrel::AttitudeSetpoint sp, sp_out;
  kestrel_lcm::attitude_setpoint_t a = encoded<kestrel_lcm::attitude_setpoint_t>(c, sp);
  a.mode = 7;
  EXPECT_EQ(c.decode(a, sp_out).field, "mode");
  a = encoded<kestrel_lcm::attitude_setpoint_t>(c, sp);
  a.attitude[0] = 2.0;
  EXPECT_EQ(c.decode(a, sp_out).field, "attitude") << "attitude + thrust mode flies the attitude: it must be a rotation";
  a.mode = 1;
  EXPECT_TRUE(c.decode(a, sp_out).ok()) << "thrust vector + yaw mode does not read it";

  // The echo of the setpoint flown: not negative, not issued after the tick
  // that flies it; not read while not valid.
  kestrel::RotorThrustSetpoint th, th_out;
  th.thrust = Eigen::Vector4d::Ones();
  th.echo = kestrel::UplinkEcho{0.020, true, 0.015};
  kestrel_lcm::rotor_thrust_setpoint_t r = encoded<kestrel_lcm::rotor_thrust_setpoint_t>(c, th, TickStamp{20, 0.020, 0, 0});
  EXPECT_TRUE(c.decode(r, th_out).ok()) << c.decode(r, th_out).what();
  r.echo_stamp = -0.001;
  EXPECT_EQ(c.decode(r, th_out).field, "echo_stamp");
  EXPECT_EQ(c.decode(r, th_out).reason, kestrel_nodes::Refusal::kOutOfRange);
  r.echo_stamp = 0.021;
  const Decoded late = c.decode(r, th_out);
  EXPECT_EQ(late.field, "echo_stamp");
  EXPECT_NE(late.what().find("after the tick that flies it"), std::string::npos) << late.what();
  r.echo_valid = false;
  EXPECT_TRUE(c.decode(r, th_out).ok()) << "an echo marked not valid is passed on as not valid";
  EXPECT_FALSE(th_out.echo.valid);

  kestrel::StateEstimate e, e_out;
  kestrel_lcm::state_estimate_t s = encoded<kestrel_lcm::state_estimate_t>(c, e);
  s.position[0] = std::nan("");
  EXPECT_TRUE(c.decode(s, e_out).ok()) << "an estimate marked invalid is passed on as invalid, its values unread";
}
