// What a node measures about its own 1 kHz loop (docs/realtime.md
// "Timing"): histograms of durations (period jitter, input-to-output time,
// end-to-end latency, setpoint age) and event counters (late, lost, missed
// ticks, ...). The loop thread records, lock-free and without allocating;
// the ROS thread reads a summary at 1 Hz (the diagnostics topic) and at exit
// (the timing file). Everything is registered at start-up.
#pragma once
#include <time.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace kestrel_nodes {

// CLOCK_MONOTONIC [ns]: the clock every node stamps with (one machine).
inline int64_t monotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// A histogram of non-negative values in bins of `resolution`, the last bin
// holding everything beyond; the maximum is kept exactly. One writer (the
// loop), any number of readers.
class Histogram {
 public:
  struct Summary {
    int64_t count{0};
    double p50{0.0}, p99{0.0}, p999{0.0}, max{0.0};
  };
  Histogram(double resolution, size_t bins)
      : resolution_(resolution), size_(bins), bins_(new std::atomic<uint32_t>[bins]()) {}

  void add(double value) {
    if (!(value >= 0.0)) value = 0.0;
    size_t b = static_cast<size_t>(value / resolution_);
    if (b >= size_) b = size_ - 1;
    bins_[b].store(bins_[b].load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    if (value > max_.load(std::memory_order_relaxed)) max_.store(value, std::memory_order_relaxed);
  }
  // Quantiles as the lower edge of the bin they fall in: exact for whole
  // numbers at resolution 1 (ticks), at most one resolution low otherwise.
  Summary summary() const;
  double resolution() const { return resolution_; }

 private:
  double quantile(double q, int64_t count) const;
  double resolution_;
  size_t size_;
  std::unique_ptr<std::atomic<uint32_t>[]> bins_;
  std::atomic<int64_t> count_{0};
  std::atomic<double> max_{0.0};
};

// The state of a node's watchdog (the failsafe that acts when the stream it
// guards stops): kNone, the node has none; kWaiting, the stream has not
// started (nothing to guard yet); kArmed, watching a live stream; kTripped,
// the failsafe acts now.
enum class WatchdogState { kNone, kWaiting, kArmed, kTripped };
const char* toString(WatchdogState s);

// A loop's histograms and counters by name, and its watchdog, as reported.
struct TimingReport {
  std::vector<std::pair<std::string, Histogram::Summary>> histograms;
  std::vector<std::pair<std::string, int64_t>> counters;
  WatchdogState watchdog{WatchdogState::kNone};
};

class LoopTiming {
 public:
  // Registered once, at start-up; the references stay valid.
  Histogram& histogram(const std::string& name, double resolution, size_t bins);
  std::atomic<int64_t>& counter(const std::string& name);
  static void increment(std::atomic<int64_t>& c, int64_t by = 1) {
    c.store(c.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
  }
  void report(TimingReport& out) const;

 private:
  std::vector<std::pair<std::string, std::unique_ptr<Histogram>>> histograms_;
  std::vector<std::pair<std::string, std::unique_ptr<std::atomic<int64_t>>>> counters_;
};

}  // namespace kestrel_nodes
