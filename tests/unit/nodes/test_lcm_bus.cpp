// LcmBus (kestrel_nodes/lcm_bus.hpp) on loopback multicast: a node reads its
// subscriptions on its own thread (no LCM receive thread at all), a stall of
// that thread is absorbed by the socket's receive buffer and what overflows
// it is counted, and a datagram that is not an LCM message for the link is
// counted or ignored, never delivered. Runs inside scripts/test's loopback
// namespace (ttl=0 ports of their own, away from config/links.yaml's).
#include <gtest/gtest.h>

#include <cmath>
#include <dirent.h>
#include <lcm/lcm.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/receive.hpp"

namespace {

int threads() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/task")) {
    while (dirent* e = readdir(d)) n += e->d_name[0] != '.';
    closedir(d);
  }
  return n;
}

kestrel_config::Link link(const std::string& channel, const std::string& url) {
  kestrel_config::Link l{channel, url, {}};
  const std::string wrong = kestrel_config::parseUdpmUrl(url, l.udpm);
  EXPECT_EQ(wrong, "") << url;
  return l;
}

kestrel_config::LinksConfig twoLinks(int recv_buf_size) {
  kestrel_config::LinksConfig c;
  const std::string opts = "?ttl=0&recv_buf_size=" + std::to_string(recv_buf_size);
  c.links["in"] = link("in", "udpm://239.255.76.67:7691" + opts);
  c.links["out"] = link("out", "udpm://239.255.76.67:7692" + opts);
  return c;
}

int64_t counter(const kestrel_nodes::LcmBus& bus, const std::string& name) {
  kestrel_nodes::TimingReport r;
  bus.report(r);
  for (const auto& c : r.counters)
    if (c.first == name) return c.second;
  ADD_FAILURE() << "no counter '" << name << "' in the bus report";
  return -1;
}

TEST(LcmBus, NoLinkGetsAReceiveThread) {
  kestrel_nodes::LcmBus bus(twoLinks(2097152), "test_bus");
  const int before = threads();
  int received = 0;
  bus.subscribe<kestrel_lcm::imu_t>("in", [&](const kestrel_lcm::imu_t&) { ++received; });
  kestrel_lcm::imu_t m{};
  bus.publish("out", m);  // a link this node only publishes on
  bus.publish("in", m);   // loopback: this process receives its own messages
  for (int i = 0; i < 20 && received == 0; ++i) bus.poll(50);
  EXPECT_EQ(received, 1) << "the message published on 'in' reaches its subscription";
  EXPECT_EQ(threads(), before) << "subscribing, publishing and polling start no thread: the caller reads the socket";
}

// Messages sent while the node is not polling; how many it then receives.
int receivedAfterABurst(kestrel_nodes::LcmBus& bus, int burst) {
  int received = 0;
  bus.subscribe<kestrel_lcm::imu_t>("in", [&](const kestrel_lcm::imu_t&) { ++received; });
  kestrel_lcm::imu_t m{};
  for (int k = 0; k < burst; ++k) {
    m.tick = k;
    bus.publish("in", m);
    if (k % 50 == 49) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the node's thread was busy all along
  while (bus.poll(50) > 0) {
  }
  return received;
}

TEST(LcmBus, TheSocketBufferHoldsAStallAndCountsWhatOverflows) {
  {
    kestrel_nodes::LcmBus bus(twoLinks(2097152), "test_bus");
    EXPECT_EQ(receivedAfterABurst(bus, 1000), 1000) << "a 1000-message stall fits the 2 MB buffer of links.yaml";
    EXPECT_EQ(counter(bus, "socket_drops"), 0);
  }
  kestrel_nodes::LcmBus bus(twoLinks(16384), "test_bus");
  const int received = receivedAfterABurst(bus, 1000);
  EXPECT_LT(received, 500) << "a 16 kB buffer overflows in the same stall (the test can tell)";
  EXPECT_EQ(counter(bus, "socket_drops"), 1000 - received) << "every datagram the kernel dropped is counted";
}

TEST(LcmBus, ForeignDatagramsAreCountedOrIgnoredNeverDelivered) {
  kestrel_nodes::LcmBus bus(twoLinks(2097152), "test_bus");
  int received = 0;
  bus.subscribe<kestrel_lcm::imu_t>("in", [&](const kestrel_lcm::imu_t&) { ++received; });
  lcm_t* raw = lcm_create("udpm://239.255.76.67:7691?ttl=0");
  ASSERT_NE(raw, nullptr);
  const uint8_t junk[5] = {1, 2, 3, 4, 5};
  lcm_publish(raw, "test_bus/in", junk, sizeof junk);  // the link's channel, not an imu_t
  kestrel_lcm::imu_t m{};
  uint8_t bytes[512];
  const int size = m.encode(bytes, 0, sizeof bytes);
  ASSERT_GT(size, 0);
  lcm_publish(raw, "other_vehicle/in", bytes, static_cast<unsigned>(size));  // another channel on the same port
  lcm_destroy(raw);
  for (int i = 0; i < 10; ++i) bus.poll(20);
  EXPECT_EQ(received, 0) << "neither the junk nor another channel's message reaches the handler";
  EXPECT_EQ(counter(bus, "undecodable"), 1) << "the junk on the link's channel is counted, the other channel is not";
  EXPECT_EQ(counter(bus, "foreign"), 1) << "the other vehicle's message is counted as foreign (docs/swarm.md)";
}

// A valid-fingerprint rotor_feedback_t with a negative rotor count killed
// the ESC (std::length_error inside LCM's decode); a NaN one reached the
// loop. Through a subscription with the codec's shape and verdict, neither
// reaches the handler, neither throws, and each is counted by link and reason.
TEST(LcmBus, MalformedAndNonFiniteMessagesAreRefusedAndCountedNeverThrown) {
  kestrel_nodes::LcmBus bus(twoLinks(2097152), "test_bus");
  const kestrel_nodes::LcmCodec codec(4);
  int received = 0;
  kestrel_nodes::RotorFeedback content;
  bus.subscribe<kestrel_lcm::rotor_feedback_t>(
      "in",
      [&](const kestrel_lcm::rotor_feedback_t& m) {
        const kestrel_nodes::Decoded d = codec.decode(m, content);
        if (d.ok()) ++received;
        return d;
      },
      {}, codec.shape<kestrel_lcm::rotor_feedback_t>());
  kestrel_lcm::rotor_feedback_t m{};
  codec.encode(kestrel_nodes::TickStamp{1, 0.001, 1, 0},
               kestrel_nodes::RotorFeedback{Eigen::Vector4d::Ones(), Eigen::Vector4d::Ones()}, m);
  std::vector<uint8_t> good(static_cast<size_t>(m.getEncodedSize()));
  m.encode(good.data(), 0, static_cast<int>(good.size()));
  std::vector<uint8_t> negative = good;
  const auto at = static_cast<size_t>(codec.shape<kestrel_lcm::rotor_feedback_t>().count_offset);
  for (size_t i = 0; i < 4; ++i) negative[at + i] = 0xFF;  // n = -1, big-endian
  m.speed[2] = std::nan("");
  std::vector<uint8_t> nan(static_cast<size_t>(m.getEncodedSize()));
  m.encode(nan.data(), 0, static_cast<int>(nan.size()));

  lcm_t* raw = lcm_create("udpm://239.255.76.67:7691?ttl=0");
  ASSERT_NE(raw, nullptr);
  lcm_publish(raw, "test_bus/in", negative.data(), static_cast<unsigned>(negative.size()));
  lcm_publish(raw, "test_bus/in", nan.data(), static_cast<unsigned>(nan.size()));
  lcm_publish(raw, "test_bus/in", good.data(), static_cast<unsigned>(good.size()));
  lcm_destroy(raw);
  for (int i = 0; i < 10 && received == 0; ++i) EXPECT_NO_THROW(bus.poll(20));
  for (int i = 0; i < 3; ++i) bus.poll(5);
  EXPECT_EQ(received, 1) << "only the well-formed message reaches the node";
  EXPECT_EQ(counter(bus, "refused_in_count"), 1) << "the negative rotor count, refused on the raw bytes";
  EXPECT_EQ(counter(bus, "refused_in_not_finite"), 1) << "the NaN rotor speed, refused by the codec";
  EXPECT_EQ(counter(bus, "refused"), 2);
  EXPECT_EQ(counter(bus, "undecodable"), 1) << "only the one that never decoded";
}

}  // namespace

namespace {

// Two hosts (docs/two_hosts.md): a node whose simulator runs on another host
// gets every message unstamped (origin 0: the stamp is that host's clock);
// otherwise the origin stamp as sent. Sent through the bus's own outlet.
TEST(LcmBus, OriginStampsOfAnotherHostsClockAreHandedOnAsUnstamped) {
  for (const bool comparable : {true, false}) {
    kestrel_config::LinksConfig links;
    links.links["in"] = link("in", "udpm://239.255.76.67:7693?ttl=0&recv_buf_size=2097152");
    kestrel_nodes::LcmBus bus(links, "test_bus", {}, comparable);
    EXPECT_EQ(bus.originsComparable(), comparable);
    const kestrel_nodes::LcmCodec codec(4);
    int64_t origin = -1, tick = -1;
    kestrel_nodes::receiveInto<kestrel_lcm::imu_t, kestrel_nodes::ImuMessage>(
        bus, "in", codec, [&](int64_t k, double, const kestrel_nodes::ImuMessage&, int64_t o) {
          tick = k;
          origin = o;
        });
    kestrel_lcm::imu_t m{};
    codec.encode(kestrel_nodes::TickStamp{7, 0.007, 123456789, 0}, kestrel_nodes::ImuMessage{}, m);
    bus.publish("in", m);
    for (int i = 0; i < 50 && tick < 0; ++i) bus.poll(20);
    ASSERT_EQ(tick, 7) << "the message must arrive (loopback multicast)";
    EXPECT_EQ(origin, comparable ? 123456789 : 0);
  }
}

}  // namespace
