// A link whose latency is modelled in simulation time (e.g. the radio
// uplink): each value pushed at tick k arrives at tick k + delay + j, with j
// a whole number of ticks drawn uniformly from [0, jitter] by a seeded
// source, so the same run always sees the same arrivals. The receiver holds
// the newest value that has arrived: a value overtaken in flight by a newer
// one (jitter larger than the push period) is discarded on arrival, as a
// vehicle discards a command older than the one it flies.
// Without jitter it is a fixed delay line: push() returns the value pushed
// delay ticks ago (the initial value until that many ticks have passed).
// At most delay + jitter + 1 values are in flight (each push adds one due
// within delay + jitter ticks, and every one due has arrived when push
// returns): the queue is sized for that once, so pushing never allocates.
#pragma once
#include <cstddef>
#include <cstdint>

#include "kestrel/common/random.hpp"
#include "kestrel/common/ring_deque.hpp"

namespace kestrel {

template <typename T>
class DelayLine {
 public:
  DelayLine(size_t delay_ticks, const T& initial, size_t jitter_ticks = 0, uint64_t seed = 0)
      : delay_(delay_ticks), jitter_(jitter_ticks), held_(initial), rng_(seed), in_flight_(delay_ticks + jitter_ticks + 1) {}

  // Pushes this tick's input and returns what the receiver holds after this
  // tick's arrivals.
  const T& push(const T& value) {
    const size_t extra = jitter_ > 0 ? static_cast<size_t>(rng_.uniform() * static_cast<double>(jitter_ + 1)) : 0;
    const int64_t arrival = tick_ + static_cast<int64_t>(delay_ + (extra > jitter_ ? jitter_ : extra));
    // In flight, ordered by arrival (ties keep push order).
    size_t at = in_flight_.size();
    while (at > 0 && in_flight_[at - 1].arrival > arrival) --at;
    in_flight_.insert(at, Packet{arrival, sequence_++, value});
    while (!in_flight_.empty() && in_flight_.front().arrival <= tick_) {
      if (in_flight_.front().sequence > held_sequence_) {
        held_ = in_flight_.front().value;
        held_sequence_ = in_flight_.front().sequence;
      } else {
        ++overtaken_;
      }
      in_flight_.pop_front();
    }
    ++tick_;
    return held_;
  }
  size_t delay() const { return delay_; }
  size_t jitter() const { return jitter_; }
  // What the receiver holds (the initial value until the first arrival),
  // and whether that is a value that arrived.
  const T& held() const { return held_; }
  bool holdsArrival() const { return held_sequence_ >= 0; }
  // Values that arrived after a newer one and were discarded.
  int64_t overtaken() const { return overtaken_; }

 private:
  struct Packet {
    int64_t arrival;
    int64_t sequence;
    T value;
  };
  size_t delay_;
  size_t jitter_;
  T held_;
  GaussianSource rng_;
  RingDeque<Packet> in_flight_;
  int64_t tick_{0};
  int64_t sequence_{0};
  int64_t held_sequence_{-1};
  int64_t overtaken_{0};
};

}  // namespace kestrel
