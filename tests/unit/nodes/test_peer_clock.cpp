// PeerClock (kestrel_nodes/peer_clock.hpp): a simulator in lockstep never
// runs more than max_lead_s ahead of a live peer; a peer not yet heard is
// waited for up to startup_wait_s, one gone quiet holds no one back; the
// slowest vehicle of a fleet always may go on (no deadlock).
#include <gtest/gtest.h>

#include "kestrel_nodes/peer_clock.hpp"

using kestrel_nodes::PeerClock;
using kestrel_nodes::PeerClockOptions;

namespace {
constexpr int64_t kSecond = 1000000000LL;

PeerClockOptions options() {
  PeerClockOptions o;
  o.max_lead_s = 0.2;
  o.stale_after_s = 2.0;
  o.startup_wait_s = 30.0;
  return o;
}
}  // namespace

TEST(PeerClock, NoPeersNeverWaits) {
  PeerClock c({}, options());
  EXPECT_TRUE(c.mayStart(0.0, 1));
  EXPECT_TRUE(c.mayStart(1e6, 2));
  EXPECT_EQ(c.holdingBack(1e6, 2), -1);
}

TEST(PeerClock, RunsAtMostMaxLeadAheadOfALivePeer) {
  PeerClock c({"b"}, options());
  const int64_t t0 = 5 * kSecond;
  c.heard(0, 1.0, t0);
  EXPECT_TRUE(c.mayStart(1.0, t0));
  EXPECT_TRUE(c.mayStart(1.2, t0)) << "exactly max_lead ahead is allowed";
  EXPECT_FALSE(c.mayStart(1.2 + 1e-3, t0)) << "one tick past max_lead must wait";
  EXPECT_EQ(c.holdingBack(1.201, t0), 0);
  c.heard(0, 1.1, t0 + kSecond / 100);
  EXPECT_TRUE(c.mayStart(1.201, t0 + kSecond / 100)) << "the peer caught up";
}

TEST(PeerClock, WaitsForAPeerNotYetHeardUpToTheStartupWait) {
  PeerClock c({"b", "c"}, options());
  const int64_t t0 = kSecond;
  c.heard(0, 0.0, t0);
  EXPECT_FALSE(c.mayStart(0.0, t0)) << "c has not been heard";
  EXPECT_EQ(c.holdingBack(0.0, t0), 1);
  EXPECT_FALSE(c.mayStart(0.0, t0 + 29 * kSecond));
  c.heard(0, 0.0, t0 + 30 * kSecond);
  EXPECT_TRUE(c.mayStart(0.0, t0 + 30 * kSecond + 1)) << "c never came: the fleet flies without it";
}

TEST(PeerClock, TheLeadOverTheSlowestPeerAsReported) {
  PeerClock c({"b", "c"}, options());
  EXPECT_EQ(c.leadOverSlowest(5.0), 0.0) << "no peer heard yet";
  c.heard(0, 4.9, kSecond);
  c.heard(1, 4.75, kSecond);
  EXPECT_NEAR(c.leadOverSlowest(5.0), 0.25, 1e-12);
  EXPECT_NEAR(c.leadOverSlowest(4.7), 0.0, 1e-12) << "behind every peer: no lead";
  // A peer gone quiet still counts here: a simulator that let it go shows the lead it took.
  EXPECT_TRUE(c.mayStart(9.0, 4 * kSecond));
  EXPECT_NEAR(c.leadOverSlowest(9.0), 4.25, 1e-12);
}

TEST(PeerClock, APeerGoneQuietHoldsNoOneBack) {
  PeerClock c({"b"}, options());
  c.heard(0, 3.0, kSecond);
  EXPECT_FALSE(c.mayStart(10.0, 2 * kSecond));
  EXPECT_FALSE(c.mayStart(10.0, 3 * kSecond)) << "2 s of silence is still alive";
  EXPECT_TRUE(c.mayStart(10.0, 3 * kSecond + 1)) << "past stale_after_s the peer is gone";
  c.heard(0, 3.0, 4 * kSecond);
  EXPECT_FALSE(c.mayStart(10.0, 4 * kSecond)) << "heard again: it holds back again";
}

// Three simulators stepping at different speeds, each with the others as
// peers: whoever is slowest may always go on, and the spread stays within
// max_lead (plus one step).
TEST(PeerClock, AFleetNeverDeadlocksAndStaysTogether) {
  const double dt = 0.001;
  const int n = 3;
  std::vector<PeerClock> clocks;
  for (int i = 0; i < n; ++i) {
    std::vector<std::string> peers;
    for (int j = 0; j < n; ++j)
      if (j != i) peers.push_back(std::to_string(j));
    clocks.emplace_back(peers, options());
  }
  std::vector<double> t(n, 0.0);
  const int speed[n] = {1, 3, 7};  // steps a vehicle tries per round
  int64_t now = kSecond;
  double widest = 0.0;
  for (int round = 0; round < 20000; ++round) {
    now += kSecond / 10000;
    for (int i = 0; i < n; ++i) {
      int slot = 0;
      for (int j = 0; j < n; ++j)
        if (j != i) clocks[i].heard(slot++, t[j], now);
    }
    bool anyone = false;
    for (int i = 0; i < n; ++i)
      for (int s = 0; s < speed[i]; ++s)
        if (clocks[i].mayStart(t[i], now)) {
          t[i] += dt;
          anyone = true;
        }
    ASSERT_TRUE(anyone) << "round " << round << ": every simulator waits (deadlock)";
    for (int i = 0; i < n; ++i)
      EXPECT_LE(clocks[i].leadOverSlowest(t[i]), 0.2 + 8 * dt + 1e-9) << "simulator " << i << " round " << round;
    widest = std::max(widest, *std::max_element(t.begin(), t.end()) - *std::min_element(t.begin(), t.end()));
  }
  EXPECT_GT(*std::min_element(t.begin(), t.end()), 19.0) << "the slowest ran every round";
  EXPECT_LE(widest, 0.2 + 8 * dt) << "spread of the fleet's sim times";
}
