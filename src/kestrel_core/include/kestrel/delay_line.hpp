// Fixed delay of a whole number of ticks, for links whose latency is
// modelled in simulation time (e.g. the radio uplink).
#pragma once
#include <cstddef>
#include <deque>

namespace kestrel {

template <typename T>
class DelayLine {
 public:
  DelayLine(size_t delay_ticks, const T& initial) : delay_(delay_ticks), initial_(initial) {}

  // Pushes this tick's input and returns the one pushed delay_ticks ago
  // (the initial value until that many ticks have passed).
  const T& push(const T& value) {
    buffer_.push_back(value);
    if (buffer_.size() > delay_ + 1) buffer_.pop_front();
    return buffer_.size() == delay_ + 1 ? buffer_.front() : initial_;
  }
  size_t delay() const { return delay_; }

 private:
  size_t delay_;
  T initial_;
  std::deque<T> buffer_;
};

}  // namespace kestrel
