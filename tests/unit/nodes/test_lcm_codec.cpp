// The LCM codec (kestrel_nodes/lcm_codec.hpp): every message decodes to
// exactly what was encoded (bit for bit: the five-node chain must give the
// in-process chain's numbers), tick and time travel along, and a refused
// message names its field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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
  ASSERT_TRUE((roundTrip<kestrel_lcm::rotor_thrust_setpoint_t>(c, th, th_out).ok()));
  EXPECT_EQ(th_out.armed, th.armed);
  EXPECT_EQ(th_out.thrust, th.thrust);
  EXPECT_EQ(th_out.unallocated, th.unallocated);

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

TEST(LcmCodec, AFeedbackOfAnotherLengthReadsAsStoppedRotors) {
  const LcmCodec c(4);
  kestrel_nodes::RotorFeedback three{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)}, out;
  ASSERT_TRUE(c.decode(encoded<kestrel_lcm::rotor_feedback_t>(c, three), out).ok());
  EXPECT_EQ(out.speed, Eigen::Vector4d::Zero().eval());
  EXPECT_EQ(out.power, Eigen::Vector4d::Zero().eval());
}
