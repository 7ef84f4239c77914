// One time for a fleet in lockstep (docs/swarm.md). Each chain's simulator
// is its own clock and runs as fast as its chain answers; side by side, the
// vehicles would drift apart in sim time, and the one /clock (published by
// one of them) would be wrong for the others. So every simulator publishes
// its own time (sim_time in its namespace) and, before it starts a tick,
// waits until no live peer is more than max_lead_s behind it. The slowest
// vehicle never waits, so the fleet cannot deadlock; each vehicle's flight
// stays the same tick for tick (lockstep decides what happens, the barrier
// only when on the wall clock).
//
// A peer counts once heard; one not yet heard is waited for up to
// startup_wait_s of wall time from the first question (launches start the
// chains one after the other), one that has gone quiet for stale_after_s
// (its run ended, or it died) no longer holds anyone back. Times are given
// by the caller (wall ns), so the rules are tested without a clock.
//
// Thread use: heard() from the ROS thread, mayStart() from the loop.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace kestrel_nodes {

struct PeerClockOptions {
  double max_lead_s{0.2};       // how far ahead of a live peer a simulator may run [sim s]
  double stale_after_s{2.0};    // a peer silent this long [wall s] holds no one back
  double startup_wait_s{60.0};  // how long a peer not yet heard is waited for [wall s]
};

class PeerClock {
 public:
  PeerClock(std::vector<std::string> peers, PeerClockOptions options)
      : options_(options), names_(std::move(peers)) {
    peers_.reserve(names_.size());
    for (size_t i = 0; i < names_.size(); ++i) peers_.push_back(std::make_unique<Peer>());
  }

  const std::vector<std::string>& names() const { return names_; }
  const PeerClockOptions& options() const { return options_; }

  // Peer i said its sim time is t at wall time now_ns.
  void heard(size_t i, double t, int64_t now_ns) {
    peers_[i]->time.store(t, std::memory_order_relaxed);
    peers_[i]->heard_ns.store(now_ns, std::memory_order_release);
  }

  // Whether a simulator at sim time t may start its tick at wall time now_ns
  // (the first call starts the startup wait).
  bool mayStart(double t, int64_t now_ns) {
    if (first_ns_ < 0) first_ns_ = now_ns;
    return holdingBack(t, now_ns) < 0;
  }

  // How far a simulator at t is ahead of the slowest peer heard, by what
  // the peers last said (their reported times are never ahead of their
  // true ones, so this bounds the true lead from above): at most max_lead_s
  // at every tick start while every peer stays live; more when one went
  // quiet and was let go. 0 before any peer is heard.
  double leadOverSlowest(double t) const {
    double lead = 0.0;
    for (const auto& p : peers_)
      if (p->heard_ns.load(std::memory_order_acquire) != 0)
        lead = std::max(lead, t - p->time.load(std::memory_order_relaxed));
    return lead;
  }

  // The first peer that holds a simulator at t back at now_ns, or -1: one
  // not heard yet while the startup wait lasts, or a live one (heard within
  // stale_after_s) more than max_lead_s behind.
  int holdingBack(double t, int64_t now_ns) const {
    for (size_t i = 0; i < peers_.size(); ++i) {
      const int64_t heard = peers_[i]->heard_ns.load(std::memory_order_acquire);
      if (heard == 0) {
        const int64_t since = first_ns_ < 0 ? 0 : now_ns - first_ns_;
        if (static_cast<double>(since) * 1e-9 < options_.startup_wait_s) return static_cast<int>(i);
        continue;  // never came: fly without it
      }
      if (static_cast<double>(now_ns - heard) * 1e-9 > options_.stale_after_s) continue;  // gone quiet
      if (peers_[i]->time.load(std::memory_order_relaxed) < t - options_.max_lead_s) return static_cast<int>(i);
    }
    return -1;
  }

 private:
  struct Peer {
    std::atomic<double> time{0.0};
    std::atomic<int64_t> heard_ns{0};  // 0: never
  };
  PeerClockOptions options_;
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<Peer>> peers_;
  int64_t first_ns_{-1};  // the loop's first question
};

}  // namespace kestrel_nodes
