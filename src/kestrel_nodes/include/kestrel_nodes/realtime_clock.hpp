// The clock node's ticks in realtime mode: absolute deadlines on
// CLOCK_MONOTONIC, one tick period apart, so a late tick is caught up and
// the average rate stays exact.
#pragma once
#include <time.h>

#include <cmath>
#include <cstdint>

namespace kestrel_nodes {

class RealtimeClock {
 public:
  // dt: the tick [s]; the first deadline is one tick from now.
  explicit RealtimeClock(double dt) : period_ns_(static_cast<int64_t>(std::llround(dt * 1e9))) {
    clock_gettime(CLOCK_MONOTONIC, &deadline_);
  }
  // Sleeps until the next deadline (returns at once when it has passed).
  void sleepToNextTick() {
    deadline_.tv_nsec += period_ns_;
    while (deadline_.tv_nsec >= 1000000000L) {
      deadline_.tv_nsec -= 1000000000L;
      ++deadline_.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline_, nullptr);
  }

 private:
  int64_t period_ns_;
  timespec deadline_;
};

}  // namespace kestrel_nodes
