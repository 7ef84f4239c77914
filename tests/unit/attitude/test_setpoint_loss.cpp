// SetpointLossFallback (kestrel/attitude/setpoint_loss.hpp): what the
// onboard loop flies when the attitude setpoints stop, and how it hands back
// when they return. A point mass stands in for the vehicle: the thrust the
// fallback asks for is its only vertical force, its accelerometer reads that
// thrust over the mass, level.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/attitude/setpoint_loss.hpp"
#include "kestrel/common/so3.hpp"

namespace {

using kestrel::AttitudeSetpoint;
using kestrel::SetpointLossFallback;
using kestrel::SetpointLossParams;

constexpr double kDt = 0.001, kMass = 0.5, kG = 9.81;

AttitudeSetpoint flying(double stamp, double yaw = 0.7) {
  AttitudeSetpoint s;
  s.stamp = stamp;
  s.armed = true;
  s.thrust = kMass * kG;
  // Tilted 0.2 rad about x, heading yaw: the position loop's last command.
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) *
               Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  s.angular_velocity = Eigen::Vector3d(0.1, 0.0, 0.0);
  return s;
}

struct PointMass {
  double z{2.0}, vz{0.0};
  Eigen::Vector3d specificForce(double thrust) const { return Eigen::Vector3d(0.0, 0.0, thrust / kMass); }
  void step(double thrust) {
    const double a = thrust / kMass - kG;
    z += vz * kDt + 0.5 * a * kDt * kDt;
    vz += a * kDt;
  }
};

TEST(SetpointLoss, AFreshSetpointPassesUnchanged) {
  SetpointLossFallback f(SetpointLossParams{}, kMass, kG);
  const AttitudeSetpoint sp = flying(1.0);
  const AttitudeSetpoint& out = f.apply(sp, 1.0 + 0.015, Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, kG), kDt);
  EXPECT_EQ(&out, &sp) << "the setpoint itself, not a copy";
  EXPECT_FALSE(f.active());
  AttitudeSetpoint disarmed;
  disarmed.stamp = 0.0;
  EXPECT_EQ(&f.apply(disarmed, 50.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), kDt), &disarmed)
      << "a disarmed vehicle stays disarmed however old its setpoint";
  EXPECT_FALSE(f.active());
}

TEST(SetpointLoss, LevelAtTheLastHeadingDescendingAtItsRateThenMotorsOff) {
  SetpointLossParams p;
  SetpointLossFallback f(p, kMass, kG);
  const AttitudeSetpoint last = flying(0.0, 0.7);
  PointMass m;
  double t = 0.0, thrust = last.thrust;
  const AttitudeSetpoint* out = &last;
  for (; t < p.timeout_s - 1e-9; t += kDt) {
    out = &f.apply(last, t, Eigen::Quaterniond::Identity(), m.specificForce(thrust), kDt);
    m.step(out->thrust);
    thrust = out->thrust;
  }
  EXPECT_FALSE(f.active()) << "within the timeout the newest setpoint flies";
  for (; t < 5.0; t += kDt) {
    out = &f.apply(last, t, Eigen::Quaterniond::Identity(), m.specificForce(thrust), kDt);
    m.step(out->thrust);
    thrust = out->thrust;
  }
  EXPECT_TRUE(f.active());
  EXPECT_EQ(f.activations(), 1);
  EXPECT_TRUE(out->armed);
  const Eigen::Vector3d body_z = out->attitude * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(body_z.z(), 1.0, 1e-12) << "level";
  EXPECT_NEAR(kestrel::yawOf(out->attitude), 0.7, 1e-9) << "the last heading";
  EXPECT_EQ(out->angular_velocity, Eigen::Vector3d::Zero()) << "no feed-forward once blended in";
  EXPECT_NEAR(m.vz, -p.descent_rate, 0.01) << "descending at descent_rate";
  EXPECT_NEAR(f.verticalSpeed(), m.vz, 1e-3) << "the accelerometer's speed is the true one here (no bias)";
  for (; t < p.timeout_s + p.motors_off_s + 0.01; t += kDt) out = &f.apply(last, t, Eigen::Quaterniond::Identity(), m.specificForce(thrust), kDt);
  EXPECT_FALSE(out->armed) << "motors off " << p.motors_off_s << " s after the loss";
}

TEST(SetpointLoss, ASetpointThatReturnsTakesOverWithoutAJump) {
  SetpointLossParams p;
  SetpointLossFallback f(p, kMass, kG);
  const AttitudeSetpoint last = flying(0.0);
  double t = 0.0;
  const Eigen::Vector3d hover(0.0, 0.0, kG);
  for (; t < 1.0; t += kDt) f.apply(last, t, Eigen::Quaterniond::Identity(), hover, kDt);
  ASSERT_TRUE(f.active());
  AttitudeSetpoint back = flying(t, 0.7);
  back.thrust = 1.2 * kMass * kG;
  double previous_thrust = f.apply(last, t, Eigen::Quaterniond::Identity(), hover, kDt).thrust;
  Eigen::Quaterniond previous_attitude = f.apply(last, t, Eigen::Quaterniond::Identity(), hover, kDt).attitude;
  double largest_thrust_step = 0.0, largest_turn = 0.0;
  for (int i = 0; i < static_cast<int>(p.blend_s / kDt) + 10; ++i, t += kDt) {
    back.stamp = t;
    const AttitudeSetpoint& out = f.apply(back, t, Eigen::Quaterniond::Identity(), hover, kDt);
    largest_thrust_step = std::max(largest_thrust_step, std::abs(out.thrust - previous_thrust));
    largest_turn = std::max(largest_turn, out.attitude.angularDistance(previous_attitude));
    previous_thrust = out.thrust;
    previous_attitude = out.attitude;
  }
  EXPECT_FALSE(f.active());
  EXPECT_LT(largest_thrust_step, 0.4 * kMass * kG * kDt / p.blend_s) << "thrust blended over blend_s (from m (g - 1) to 1.2 m g)";
  EXPECT_LT(largest_turn, 0.2 * kDt / p.blend_s + 1e-9) << "attitude slerped over blend_s";
  back.stamp = t;
  EXPECT_EQ(&f.apply(back, t, Eigen::Quaterniond::Identity(), hover, kDt), &back) << "then the setpoint itself";
}

}  // namespace
