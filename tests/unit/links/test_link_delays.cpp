// The modelled links (kestrel/links/): the uplink delay is the seeded
// jittery delay line in ticks, the telemetry delay hands every sample over
// delay ticks late, once and in order, whatever order it was sent in.
#include <gtest/gtest.h>

#include <vector>

#include "kestrel/common/delay_line.hpp"
#include "kestrel/links/link_ticks.hpp"
#include "kestrel/links/telemetry_delay.hpp"
#include "kestrel/links/uplink_delay.hpp"

TEST(LinkTicks, RoundsToTheNearestTick) {
  EXPECT_EQ(kestrel::linkTicks(0.005, 0.001), 5);
  EXPECT_EQ(kestrel::linkTicks(0.0149999, 0.001), 15);
  EXPECT_EQ(kestrel::linkTicks(0.0, 0.001), 0);
}

TEST(UplinkDelay, IsTheSeededDelayLineInTicks) {
  // 5 ms late plus up to 7 ms of jitter: the same arrivals as the delay line
  // the chain used before, from the same seed.
  kestrel::UplinkDelay uplink(0.005, 0.007, 42, 0.001);
  kestrel::DelayLine<kestrel::AttitudeSetpoint> line(5, kestrel::AttitudeSetpoint{}, 7, 42);
  EXPECT_EQ(uplink.delayTicks(), 5u);
  EXPECT_EQ(uplink.jitterTicks(), 7u);
  for (int k = 0; k < 500; ++k) {
    kestrel::AttitudeSetpoint sp;
    sp.stamp = 0.001 * k;
    sp.armed = true;
    const double a = uplink.push(sp).stamp, b = line.push(sp).stamp;
    ASSERT_EQ(a, b) << "tick " << k;
  }
  EXPECT_EQ(uplink.overtaken(), line.overtaken());
  EXPECT_GT(uplink.overtaken(), 0) << "jitter wider than the push period overtakes";
}

TEST(UplinkDelay, HoldsADisarmedSetpointUntilTheFirstArrives) {
  kestrel::UplinkDelay uplink(0.003, 0.0, 0, 0.001);
  kestrel::AttitudeSetpoint armed;
  armed.armed = true;
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(uplink.push(armed).armed) << "tick " << k;
  EXPECT_TRUE(uplink.push(armed).armed);
}

TEST(TelemetryDelay, DeliversTheSampleOfTickJAtTickJPlusDelay) {
  kestrel::TelemetryDelay<int> link(0.010, 0.001);
  ASSERT_EQ(link.delayTicks(), 10);
  for (int k = 0; k < 30; ++k) {
    link.send(k, 1000 + k);
    std::vector<int> now;
    link.deliver(k, [&](int s) { now.push_back(s); });
    if (k < 10) EXPECT_TRUE(now.empty()) << "tick " << k;
    else EXPECT_EQ(now, std::vector<int>{1000 + k - 10}) << "tick " << k;
  }
}

TEST(TelemetryDelay, SortsLateAndRepeatedSendsAndDropsWhatIsAlreadyDelivered) {
  kestrel::TelemetryDelay<int> link(0.002, 0.001);
  link.send(1, 1);
  link.send(0, 0);
  link.send(1, 1);
  std::vector<int> got;
  auto take = [&](int s) { got.push_back(s); };
  link.deliver(3, take);
  EXPECT_EQ(got, (std::vector<int>{0, 1}));
  link.send(0, 0);  // resent after it was delivered
  link.send(3, 3);
  link.deliver(5, take);
  EXPECT_EQ(got, (std::vector<int>{0, 1, 3}));
}

TEST(TelemetryDelay, IsReadyWhenTheSampleDueIsThereOrCanNoLongerCome) {
  kestrel::TelemetryDelay<int> link(0.002, 0.001);
  EXPECT_TRUE(link.ready(1)) << "nothing due before tick 2";
  EXPECT_FALSE(link.ready(2)) << "the sample of tick 0 is due";
  link.send(0, 0);
  EXPECT_TRUE(link.ready(2));
  link.deliver(2, [](int) {});
  EXPECT_TRUE(link.ready(2)) << "already delivered";
  EXPECT_FALSE(link.ready(3));
  link.send(2, 2);  // the sample of tick 1 was lost
  EXPECT_TRUE(link.ready(3)) << "a later sample is here: the one due will not come";
  link.send(1, 1);
  EXPECT_TRUE(link.ready(3));
  link.deliver(3, [](int) {});
  EXPECT_TRUE(link.ready(4));
}
