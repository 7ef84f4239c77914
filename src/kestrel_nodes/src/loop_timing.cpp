#include "kestrel_nodes/loop_timing.hpp"

#include <cmath>

namespace kestrel_nodes {

const char* toString(WatchdogState s) {
  switch (s) {
    case WatchdogState::kNone: return "none";
    case WatchdogState::kWaiting: return "waiting";
    case WatchdogState::kArmed: return "armed";
    case WatchdogState::kTripped: return "tripped";
  }
  return "?";
}

double Histogram::quantile(double q, int64_t count) const {
  const int64_t rank = static_cast<int64_t>(std::ceil(q * static_cast<double>(count)));
  int64_t seen = 0;
  for (size_t b = 0; b < size_; ++b) {
    seen += bins_[b].load(std::memory_order_relaxed);
    if (seen >= rank) return b + 1 == size_ ? max_.load(std::memory_order_relaxed) : static_cast<double>(b) * resolution_;
  }
  return max_.load(std::memory_order_relaxed);
}

Histogram::Summary Histogram::summary() const {
  Summary s;
  s.count = count_.load(std::memory_order_relaxed);
  if (s.count == 0) return s;
  s.p50 = quantile(0.5, s.count);
  s.p99 = quantile(0.99, s.count);
  s.p999 = quantile(0.999, s.count);
  s.max = max_.load(std::memory_order_relaxed);
  return s;
}

Histogram& LoopTiming::histogram(const std::string& name, double resolution, size_t bins) {
  for (auto& h : histograms_)
    if (h.first == name) return *h.second;
  histograms_.emplace_back(name, std::make_unique<Histogram>(resolution, bins));
  return *histograms_.back().second;
}

std::atomic<int64_t>& LoopTiming::counter(const std::string& name) {
  for (auto& c : counters_)
    if (c.first == name) return *c.second;
  counters_.emplace_back(name, std::make_unique<std::atomic<int64_t>>(0));
  return *counters_.back().second;
}

void LoopTiming::report(TimingReport& out) const {
  for (const auto& h : histograms_) out.histograms.emplace_back(h.first, h.second->summary());
  for (const auto& c : counters_) out.counters.emplace_back(c.first, c.second->load(std::memory_order_relaxed));
}

}  // namespace kestrel_nodes
