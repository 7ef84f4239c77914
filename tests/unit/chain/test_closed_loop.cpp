// The whole hierarchy in one process on the AR.Drone: takeoff, hover, a 1 m
// step, land. Same laws and tick order as the multi-process chain.
#include <gtest/gtest.h>

#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel/eval/step_metrics.hpp"
#include "kestrel_config/config.hpp"

namespace {

kestrel::ChainConfig ardrone() {
  const std::string dir = KESTREL_CONFIG_DIR;
  return kestrel_config::loadChain(dir + "/vehicles/ardrone.yaml", dir + "/controllers/ardrone.yaml",
                                   dir + "/links.yaml");
}

void run(kestrel::InProcessChain& c, double seconds, std::vector<kestrel::TrajectorySample>* log = nullptr) {
  const int n = static_cast<int>(seconds / c.sim().options().dt + 0.5);
  for (int i = 0; i < n; ++i) {
    c.step();
    if (log) log->push_back({c.sim().time(), c.sim().state().position});
  }
}

TEST(ClosedLoop, TakeoffHoverStepLand) {
  kestrel::InProcessChain c(ardrone());
  run(c, 0.1);
  ASSERT_TRUE(c.position().supervisor().takeoff(1.0).accepted);
  run(c, 6.0);
  ASSERT_EQ(c.position().supervisor().state(), kestrel::FlightState::kFlying);

  std::vector<kestrel::TrajectorySample> hover;
  run(c, 5.0, &hover);
  const double hover_err = kestrel::maxDeviation(hover, Eigen::Vector3d(0, 0, 1.0));
  EXPECT_LT(hover_err, 0.02) << "hover error over 5 s";

  std::vector<kestrel::TrajectorySample> step;
  const double t0 = c.sim().time();
  ASSERT_TRUE(c.position().supervisor().goTo(Eigen::Vector3d(1.0, 0.0, 1.0), 0.0).accepted);
  run(c, 6.0, &step);
  const kestrel::StepResponse r = kestrel::analyseStep(step, t0, {0, 0, 1}, {1, 0, 1}, 0.05);
  EXPECT_GE(r.settling_time, 0.0);
  EXPECT_LT(r.settling_time, 3.0);
  EXPECT_LT(r.overshoot, 0.20);
  std::printf("hover max error %.4f m, step settling %.3f s overshoot %.1f %%\n", hover_err, r.settling_time,
              100 * r.overshoot);

  ASSERT_TRUE(c.position().supervisor().land().accepted);
  run(c, 8.0);
  EXPECT_EQ(c.position().supervisor().state(), kestrel::FlightState::kLanded);
  EXPECT_TRUE(c.sim().onGround());
  EXPECT_NEAR(c.sim().state().position.z(), 0.0, 1e-9);
  run(c, 1.0);
  EXPECT_LT(c.sim().rotorSpeeds().maxCoeff(), 1.0) << "motors must be stopped after landing";
}

}  // namespace
