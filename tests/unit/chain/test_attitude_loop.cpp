// The onboard loop around the laws: the two attitude setpoint modes give the
// same flight, a refused input keeps the last good torque, the truth source
// reads the simulator, and the whole chain flies with the thrust-vector mode.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "attitude_test_helpers.hpp"
#include "kestrel/attitude/attitude_loop.hpp"
#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel/common/so3.hpp"
#include "kestrel/eval/step_metrics.hpp"
#include "kestrel_config/config.hpp"
#include "shipped_config.hpp"

namespace {

using attitude_test::angleBetween;
using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kDeg = M_PI / 180.0;
const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::ChainConfig ardrone() { return shipped::ardroneChain(); }

kestrel::ImuReading level() {
  kestrel::ImuReading imu;
  imu.specific_force = Vector3d(0.0, 0.0, 9.81);
  return imu;
}

TEST(AttitudeLoop, ThrustVectorAndYawIsTheSameCommandAsAttitudeAndThrust) {
  const kestrel::ChainConfig c = ardrone();
  kestrel::AttitudeLoop a(c.nominal, c.estimator, c.attitude, 1e-3), b(c.nominal, c.estimator, c.attitude, 1e-3);
  kestrel::AttitudeSetpoint q;
  q.armed = true;
  q.thrust = 3.5;
  q.attitude = kestrel::attitudeFromThrustAndYaw(Vector3d(0.1, -0.05, 1.0).normalized(), 0.4);
  kestrel::AttitudeSetpoint v = q;
  v.mode = kestrel::AttitudeSetpointMode::kThrustVectorYaw;
  v.thrust_vector = q.attitude * Vector3d(0.0, 0.0, 3.5);
  v.yaw = 0.4;
  // First tick: the vehicle is level, so the vector mode's collective is the
  // vector's vertical component (its projection on the current body z).
  const kestrel::RotorThrustSetpoint ra = a.update(level(), q, 0.0);
  const kestrel::RotorThrustSetpoint rb = b.update(level(), v, 0.0);
  EXPECT_NEAR(rb.thrust.sum(), v.thrust_vector.z(), 1e-9) << "collective = T . b3 (level)";
  EXPECT_NEAR(ra.thrust.sum(), 3.5, 1e-9);
  EXPECT_NEAR((a.torque() - b.torque()).norm(), 0.0, 1e-9) << "the same attitude reference, the same torque";
}

TEST(AttitudeLoop, RefusedInputKeepsTheLastGoodTorque) {
  const kestrel::ChainConfig c = ardrone();
  kestrel::AttitudeLoop loop(c.nominal, c.estimator, c.attitude, 1e-3);
  kestrel::AttitudeSetpoint sp;
  sp.armed = true;
  sp.thrust = 3.3;
  sp.attitude = Quaterniond(Eigen::AngleAxisd(5.0 * kDeg, Vector3d::UnitX()));
  loop.update(level(), sp, 0.0);
  const Vector3d good = loop.torque();
  sp.attitude = Quaterniond(std::numeric_limits<double>::quiet_NaN(), 0, 0, 0);
  const kestrel::RotorThrustSetpoint r = loop.update(level(), sp, 1e-3);
  EXPECT_EQ(loop.refusedTicks(), 1);
  EXPECT_TRUE(r.thrust.allFinite());
  EXPECT_NEAR((loop.torque() - good).norm(), 0.0, 1e-15);
}

TEST(AttitudeLoop, TruthSourceReadsTheSimulatorState) {
  kestrel::ChainConfig c = ardrone();
  c.estimator.source = kestrel::AttitudeSource::kTruth;
  kestrel::AttitudeLoop loop(c.nominal, c.estimator, c.attitude, 1e-3);
  kestrel::RigidBodyState truth;
  truth.attitude = Quaterniond(Eigen::AngleAxisd(0.3, Vector3d::UnitY()));
  kestrel::AttitudeSetpoint sp;
  sp.armed = true;
  loop.update(level(), sp, 0.0, &truth);  // the IMU says level; the truth says pitched
  EXPECT_LT(angleBetween(loop.attitude(), truth.attitude), 1e-12);
}

TEST(AttitudeLoop, WholeChainFliesWithTheThrustVectorMode) {
  kestrel::ChainConfig c = ardrone();
  c.setpoint_mode = kestrel::AttitudeSetpointMode::kThrustVectorYaw;
  kestrel::InProcessChain chain(c);
  ASSERT_TRUE(chain.position().supervisor().takeoff(1.0).accepted);
  for (int k = 0; k < 6000; ++k) chain.step();
  std::vector<kestrel::TrajectorySample> hover;
  for (int k = 0; k < 5000; ++k) {
    chain.step();
    hover.push_back({chain.sim().time(), chain.sim().state().position});
  }
  EXPECT_EQ(chain.attitudeSetpoint().mode, kestrel::AttitudeSetpointMode::kThrustVectorYaw);
  EXPECT_LT(kestrel::maxDeviation(hover, Vector3d(0, 0, 1)), 0.02) << "hover at 1 m [m]";
  ASSERT_TRUE(chain.position().supervisor().goTo(Vector3d(1.0, 0.0, 1.0), 0.0).accepted);
  for (int k = 0; k < 5000; ++k) chain.step();
  EXPECT_LT((chain.sim().state().position - Vector3d(1.0, 0.0, 1.0)).norm(), 0.05) << "1 m step reached [m]";
}

}  // namespace
