// The position loop without a valid estimate (the predictor's horizon past
// its limit): its held command keeps the stamp of when it was computed, so
// the attitude loop sees it age (its setpoint-loss descent, docs/safety.md);
// the stamp is current again with the next valid estimate.
#include <gtest/gtest.h>

#include "kestrel/position/position_loop.hpp"

TEST(PositionLoop, WithoutAValidEstimateTheHeldCommandAges) {
  kestrel::VehicleParams vehicle;
  kestrel::PositionLoop loop(vehicle, kestrel::PdPositionParams{}, kestrel::SupervisorParams{}, 0.001, 10);
  kestrel::StateEstimate x;
  x.valid = true;
  x.position = Eigen::Vector3d(0.0, 0.0, 1.0);
  ASSERT_TRUE(loop.resumeInFlight(x).accepted);
  int64_t k = 0;
  for (; k < 100; ++k) {
    x.stamp = 0.001 * static_cast<double>(k);
    EXPECT_DOUBLE_EQ(loop.update(k, x).stamp, 0.001 * static_cast<double>(k)) << "tick " << k << ": current";
  }
  const double last = 0.001 * static_cast<double>(k - 1);  // the last tick with a valid estimate
  x.valid = false;
  for (; k < 400; ++k) {
    const kestrel::AttitudeSetpoint sp = loop.update(k, x);
    ASSERT_TRUE(sp.armed);
    ASSERT_DOUBLE_EQ(sp.stamp, last) << "tick " << k << ": the command of " << last << " s, ageing";
  }
  x.valid = true;
  for (; k < 420; ++k) x.stamp = 0.001 * static_cast<double>(k), loop.update(k, x);
  EXPECT_DOUBLE_EQ(loop.update(k, x).stamp, 0.001 * static_cast<double>(k)) << "current again";
}
