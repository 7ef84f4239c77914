// Every shipped vehicle loads, validates and flies with its shipped
// controllers in the in-process chain: takeoff, hover, a 1 m step, land.
#include <gtest/gtest.h>

#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel/eval/step_metrics.hpp"
#include "kestrel_config/config.hpp"

namespace {

class ShippedVehicle : public ::testing::TestWithParam<std::string> {};

void run(kestrel::InProcessChain& c, double seconds, std::vector<kestrel::TrajectorySample>* log = nullptr) {
  const int n = static_cast<int>(seconds / c.sim().options().dt + 0.5);
  for (int i = 0; i < n; ++i) {
    c.step();
    if (log) log->push_back({c.sim().time(), c.sim().state().position});
  }
}

TEST_P(ShippedVehicle, TakeoffHoverStepLand) {
  const std::string dir = KESTREL_CONFIG_DIR;
  const std::string name = GetParam();
  kestrel::InProcessChain c(kestrel_config::loadChain(dir + "/vehicles/" + name + ".yaml",
                                                      dir + "/controllers/" + name + ".yaml", dir + "/links.yaml"));
  run(c, 0.1);
  ASSERT_TRUE(c.position().supervisor().takeoff(1.0).accepted);
  run(c, 8.0);
  ASSERT_EQ(c.position().supervisor().state(), kestrel::FlightState::kFlying) << name;
  std::vector<kestrel::TrajectorySample> hover;
  run(c, 5.0, &hover);
  EXPECT_LT(kestrel::maxDeviation(hover, {0, 0, 1}), 0.02) << name << ": hover error over 5 s [m]";
  std::vector<kestrel::TrajectorySample> step;
  const double t0 = c.sim().time();
  ASSERT_TRUE(c.position().supervisor().goTo({1, 0, 1}, 0.0).accepted);
  run(c, 8.0, &step);
  const kestrel::StepResponse r = kestrel::analyseStep(step, t0, {0, 0, 1}, {1, 0, 1}, 0.05);
  EXPECT_GE(r.settling_time, 0.0) << name << ": never settled, final error " << r.final_error;
  EXPECT_LT(r.settling_time, 4.0) << name << ": settling time into 5 cm [s]";
  EXPECT_LT(r.overshoot, 0.20) << name << ": overshoot";
  ASSERT_TRUE(c.position().supervisor().land().accepted);
  run(c, 10.0);
  EXPECT_EQ(c.position().supervisor().state(), kestrel::FlightState::kLanded) << name;
}

INSTANTIATE_TEST_SUITE_P(Config, ShippedVehicle, ::testing::Values("ardrone", "crazyflie2", "heavy_quad"));

}  // namespace
