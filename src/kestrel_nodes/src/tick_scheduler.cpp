#include "kestrel_nodes/tick_scheduler.hpp"

#include <limits>

namespace kestrel_nodes {

bool TickScheduler::ready() const {
  if (!lockstep_) return true;
  if (trigger_ && !started_) return false;
  for (const detail::InputBase* in : inputs_)
    if (!in->ready(next_)) return false;
  for (const auto& gate : gates_)
    if (!gate(next_)) return false;
  return true;
}

void TickScheduler::finish(int64_t k) {
  for (detail::InputBase* in : inputs_) in->computed(k);
  next_ = k + 1;
}

void TickScheduler::advance() { finish(next_); }

int TickScheduler::run(const Compute& compute) {
  int computed = 0;
  if (lockstep_) {
    for (;;) {
      if (trigger_ && !started_) {
        const std::optional<int64_t> first = trigger_->oldestTick();
        if (!first) break;
        next_ = *first;
        started_ = true;
      }
      for (detail::InputBase* in : inputs_) in->handOver(next_);
      if (!ready()) break;
      compute(next_, trigger_ ? trigger_->timeAt(next_) : 0.0);
      finish(next_);
      ++computed;
    }
    if (resend_requested_) {
      resend_requested_ = false;
      if (resend_) resend_();
    }
    return computed;
  }
  for (detail::InputBase* in : inputs_) in->handOver(std::numeric_limits<int64_t>::max());
  while (trigger_) {
    const std::optional<int64_t> k = trigger_->oldestTick();
    if (!k) break;
    compute(*k, trigger_->timeAt(*k));
    finish(*k);
    ++computed;
  }
  if (watchdog_) {
    const auto w = watchdog_->newestStamp();
    const auto last_trigger = trigger_ ? trigger_->newestStamp() : std::nullopt;
    if (w && (!last_trigger || w->second - last_trigger->second > watchdog_timeout_s_) && w->first >= next_) {
      compute(w->first, w->second);
      finish(w->first);
      ++computed;
    }
  }
  return computed;
}

}  // namespace kestrel_nodes
