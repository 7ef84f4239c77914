// The telemetry down from the vehicle (the onboard IMU to the predictor,
// predictor.imu_telemetry), as a stage: the sample of tick j is delivered at
// tick j + delay, every sample once and in tick order. Samples may be sent in
// any order (over LCM they come when they come); one sent for a tick already
// delivered, or sent twice, is ignored. The in-process chain sends and
// delivers once per tick; the predictor node sends each sample as it arrives
// and delivers at each tick it computes, so both feed the same samples at the
// same ticks.
#pragma once
#include <cstdint>
#include <utility>

#include "kestrel/common/ring_deque.hpp"
#include "kestrel/links/link_ticks.hpp"

namespace kestrel {

template <typename Sample>
class TelemetryDelay {
 public:
  // delay_s: ChainConfig::telemetry_delay_s [s]; dt the tick [s].
  TelemetryDelay(double delay_s, double dt)
      : delay_(linkTicks(delay_s, dt)), held_(static_cast<size_t>(delay_ > 0 ? delay_ : 0) + 2) {}

  int64_t delayTicks() const { return delay_; }

  void send(int64_t tick, const Sample& s) {
    if (tick <= delivered_until_) return;
    size_t at = held_.size();
    while (at > 0 && held_[at - 1].first > tick) --at;
    if (at > 0 && held_[at - 1].first == tick) return;
    held_.insert(at, {tick, s});
  }

  // Whether tick `now` can be delivered without a gap: nothing is due, the
  // sample due (sent at now - delay) is here, or a later one is (the one due
  // was lost and will not come). A lockstep receiver waits until it is.
  bool ready(int64_t now) const {
    const int64_t due = now - delay_;
    if (due < 0 || due <= delivered_until_) return true;
    if (!held_.empty() && held_.front().first > due) return true;
    for (size_t i = 0; i < held_.size(); ++i) {
      if (held_[i].first == due) return true;
      if (held_[i].first > due) break;
    }
    return false;
  }

  // Hands every held sample sent at or before now - delay to take(sample),
  // oldest first; later sends for those ticks are ignored.
  template <typename Take>
  void deliver(int64_t now, Take&& take) {
    const int64_t due = now - delay_;
    while (!held_.empty() && held_.front().first <= due) {
      take(held_.front().second);
      held_.pop_front();
    }
    if (due > delivered_until_) delivered_until_ = due;
  }

 private:
  int64_t delay_;
  // By tick. Sized for a sender one tick ahead of delivery (delay + 1 held,
  // as the in-process chain sends); one further ahead makes it grow.
  RingDeque<std::pair<int64_t, Sample>> held_;
  int64_t delivered_until_{-1};
};

}  // namespace kestrel
