// LcmBus (kestrel_nodes/lcm_bus.hpp) on loopback multicast: only the links a
// node subscribes on get a receive thread, and a subscription queues the
// link's queue_capacity messages while the node's thread is busy (LCM's own
// default, 30, would drop the rest). Runs inside scripts/test's loopback
// namespace (ttl=0 ports of their own, away from config/links.yaml's).
#include <gtest/gtest.h>
#include <dirent.h>

#include <chrono>
#include <string>
#include <thread>

#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_nodes/lcm_bus.hpp"

namespace {

int threads() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/task")) {
    while (dirent* e = readdir(d)) n += e->d_name[0] != '.';
    closedir(d);
  }
  return n;
}

kestrel_config::LinksConfig twoLinks(int queue_capacity) {
  kestrel_config::LinksConfig c;
  c.links["in"] = {"in", "udpm://239.255.76.67:7691?ttl=0", queue_capacity};
  c.links["out"] = {"out", "udpm://239.255.76.67:7692?ttl=0", queue_capacity};
  return c;
}

TEST(LcmBus, OnlySubscribedLinksGetAReceiveThread) {
  kestrel_nodes::LcmBus bus(twoLinks(1000), "test_bus");
  const int before = threads();
  kestrel_lcm::imu_t m{};
  bus.publish("out", m);  // a link this node only publishes on
  bus.poll(0);
  EXPECT_EQ(threads(), before) << "publishing and polling must not start a receive thread for 'out'";
  bus.subscribe<kestrel_lcm::imu_t>("in", [](const kestrel_lcm::imu_t&) {});
  bus.poll(0);
  EXPECT_EQ(threads(), before + 1) << "one receive thread, for the subscribed link 'in'";
}

// Messages sent while the node is not polling; how many it then receives.
int receivedAfterABurst(int queue_capacity, int burst) {
  kestrel_nodes::LcmBus bus(twoLinks(queue_capacity), "test_bus");
  int received = 0;
  bus.subscribe<kestrel_lcm::imu_t>("in", [&](const kestrel_lcm::imu_t&) { ++received; });
  bus.poll(0);  // the receive thread is up
  kestrel_lcm::imu_t m{};
  for (int k = 0; k < burst; ++k) {
    m.tick = k;
    bus.publish("in", m);  // loopback: this process receives its own messages
    if (k % 50 == 49) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // stay within the socket buffer
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the node's thread was busy all along
  while (bus.poll(50) > 0) {
  }
  return received;
}

TEST(LcmBus, TheQueueHoldsTheLinksCapacityWhileTheNodeIsBusy) {
  EXPECT_EQ(receivedAfterABurst(1000, 500), 500) << "a 500-message stall fits a 1000-message queue";
  const int small = receivedAfterABurst(30, 500);
  EXPECT_LT(small, 100) << "with LCM's default of 30 the burst overflows the queue (the test can tell)";
}

}  // namespace
