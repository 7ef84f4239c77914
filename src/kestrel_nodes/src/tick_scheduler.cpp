#include "kestrel_nodes/tick_scheduler.hpp"

#include <cmath>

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

bool TickScheduler::wakesFor(const detail::InputBase& input) const {
  if (!trigger_ || &input == trigger_ || !started_) return true;
  if (lockstep_) return trigger_->ready(next_) && !input.ready(next_);
  if (waiting_tick_ >= 0 && input.waitingFor(waiting_tick_)) return true;
  if (&input == watchdog_) {
    // Armed two ticks after the last trigger (or before the first): the
    // watchdog then computes on each of this input's messages, as it must.
    const TickStamp last = trigger_->newestStamp();
    return last.tick < 0 || monotonicNs() - last.received_ns > static_cast<int64_t>(2e9 * dt_);
  }
  return false;
}

void TickScheduler::armAllocationCount(double t) {
  if (counting_allocations_ || !alloc_arm_ || !(t >= count_allocations_from_s_)) return;
  counting_allocations_ = true;
  alloc_arm_();  // this thread, for the rest of the loop
}

void TickScheduler::computeTick(const Compute& compute, const TickStamp& stamp) {
  armAllocationCount(stamp.t);
  // Period jitter: how far the trigger's arrival interval is from one tick.
  if (stamp.received_ns > 0 && current_.received_ns > 0 && stamp.tick == current_.tick + 1)
    period_jitter_->add(std::fabs(static_cast<double>(stamp.received_ns - current_.received_ns) * 1e-3 - dt_ * 1e6));
  current_ = stamp;
  compute(stamp.tick, stamp.t);
  if (stamp.received_ns > 0) input_to_output_->add(static_cast<double>(monotonicNs() - stamp.received_ns) * 1e-3);
  LoopTiming::increment(*computed_);
}

int TickScheduler::run(const Compute& compute) {
  int computed = 0;
  if (lockstep_) {
    for (;;) {
      if (trigger_ && !started_) {
        const int64_t first = trigger_->oldestFrom(0);
        if (first < 0) break;
        next_ = first;
        started_ = true;
      }
      handOver(next_);
      if (!ready()) break;
      computeTick(compute, trigger_ ? trigger_->slotStampAt(next_) : TickStamp{next_, 0.0, 0, 0});
      ++next_;
      ++computed;
    }
    if (resend_requested_) {
      resend_requested_ = false;
      if (resend_) resend_();
    }
    return computed;
  }
  wait_until_ns_ = 0;
  waiting_tick_ = -1;
  while (trigger_) {
    const int64_t k = trigger_->oldestFrom(started_ ? next_ : 0);
    if (k < 0) break;
    if (realtime_wait_ns_ > 0) {
      const int64_t until = trigger_->stampAt(k).received_ns + realtime_wait_ns_;
      bool waiting = false;
      for (const detail::InputBase* in : inputs_) waiting = waiting || in->waitingFor(k);
      if (waiting && monotonicNs() < until) {
        wait_until_ns_ = until;
        waiting_tick_ = k;
        break;
      }
    }
    if (started_ && k > next_) LoopTiming::increment(*missed_, k - next_);
    started_ = true;
    handOver(k);
    computeTick(compute, trigger_->stampAt(k));
    next_ = k + 1;
    trigger_next_ = next_;
    ++computed;
  }
  if (watchdog_) {
    const TickStamp w = watchdog_->newestStamp();
    const TickStamp last_trigger = trigger_ ? trigger_->newestStamp() : TickStamp{};
    if (w.tick >= 0 && (last_trigger.tick < 0 || w.t - last_trigger.t > watchdog_timeout_s_) && w.tick >= next_) {
      handOver(w.tick);
      computeTick(compute, w);
      LoopTiming::increment(*watchdog_ticks_);
      next_ = w.tick + 1;
      started_ = true;
      ++computed;
    }
  }
  return computed;
}

void TickScheduler::report(TimingReport& out) const {
  timing_.report(out);
  if (counting_allocations_) out.counters.emplace_back("allocations", static_cast<int64_t>(alloc_count_()));
  for (const detail::InputBase* in : inputs_) {
    out.counters.emplace_back("lost_" + in->name(), in->lost());
    if (!lockstep_) out.counters.emplace_back("late_" + in->name(), in->late());
    if (!lockstep_) out.counters.emplace_back("stale_" + in->name(), in->stale());
    if (in->refusedTicks() > 0) out.counters.emplace_back("refused_" + in->name() + "_tick", in->refusedTicks());
    if (in->injected() > 0) out.counters.emplace_back("injected_loss_" + in->name(), in->injected());
  }
}

}  // namespace kestrel_nodes
