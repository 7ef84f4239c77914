// From a node's 1 kHz loop to its ROS thread without allocating or blocking
// the loop: a single-producer single-consumer ring of snapshots, allocated
// at start-up. The loop pushes (a copy into a free slot: Eigen vectors keep
// their storage when their size stays); the ROS thread (a wall timer on the
// spinner) pops them in order and builds and publishes the ROS messages, so
// ROS serialisation and its allocations never run on the loop. A full ring
// drops the snapshot and counts it (dropped()).
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace kestrel_nodes {

// Snapshots a node's handoff holds. A drain publishes up to this many
// messages at once (after the ROS thread was held up), so the publishers it
// feeds are advertised with a queue this long: roscpp drops whatever exceeds
// a publisher's queue, and a test or a recording would lose those samples.
constexpr size_t kHandoffCapacity = 64;

template <typename T>
class LoopHandoff {
 public:
  // capacity: snapshots in flight; prototype: a snapshot with every vector
  // at its final size (so pushes never resize).
  LoopHandoff(size_t capacity, const T& prototype) : slots_(capacity + 1, prototype) {}

  // Loop thread.
  bool push(const T& v) {
    const size_t head = head_.load(std::memory_order_relaxed);
    const size_t next = (head + 1) % slots_.size();
    if (next == tail_.load(std::memory_order_acquire)) {
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return false;
    }
    slots_[head] = v;
    head_.store(next, std::memory_order_release);
    return true;
  }
  // ROS thread: the oldest snapshot, or false when there is none.
  bool pop(T& out) {
    const size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail];
    tail_.store((tail + 1) % slots_.size(), std::memory_order_release);
    return true;
  }
  int64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<T> slots_;
  std::atomic<size_t> head_{0}, tail_{0};
  std::atomic<int64_t> dropped_{0};
};

// How often (wall time) the ROS thread drains a handoff whose snapshots come
// every content_period_s of sim time. Realtime: at that period, one snapshot
// a wake-up (each wake-up of a roscpp timer costs two threads a context
// switch). Lockstep runs 10-15x faster than real time: every 5 ms at most,
// so that a drain publishes a few messages, never more than a publisher's
// queue holds (a burst larger than that is dropped by roscpp).
inline double handoffDrainPeriod(bool lockstep, double content_period_s) {
  return lockstep ? std::min(content_period_s, 0.005) : content_period_s;
}

}  // namespace kestrel_nodes
