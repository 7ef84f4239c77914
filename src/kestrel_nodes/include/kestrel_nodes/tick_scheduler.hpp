// When a node computes a tick, in both time modes (docs/realtime.md). No
// ROS, no LCM: the node hands each decoded message to one of its inputs and
// calls run() after every poll of the bus.
//
// Lockstep: tick k is computed once every input has what tick k needs, in
// tick order, each tick once:
//   Trigger<T>  the message of tick k (the first to arrive fixes the first
//               tick, so a node started late joins at the tick in flight);
//   Join<T>     the message of tick k - lag (lag 0: of tick k). With a lag,
//               tick k may also go on when k - lag is before the first
//               message or a later message is here (k - lag was lost): it
//               then reads the newest message before k - lag, or none;
//   Stream<T>   every message up to tick k - lag, each handed to the node
//               once and in tick order before tick k (the predictor's
//               command history: lag 1);
//   waitFor()   a condition of the node's own (the predictor's telemetry
//               link holding the IMU sample due at k).
// Resend: a Trigger or lag-0 Join message for a tick already computed means
// its sender did not get this node's output for that tick (the simulator
// repeats a tick whose motor command did not come back); run() then calls
// the resend action once, which repeats the node's last output.
//
// Realtime (event-driven): every Trigger message computes its tick once, in
// tick order (one older than the last computed from a trigger message is
// dropped; a gap in the ticks is counted as missed). Joins and Streams read by tick exactly as in
// lockstep when their message is on time: a Join reads the message of
// k - lag, a Stream hands over every message up to k - lag. A message that
// is not there yet when tick k is computed is late: the Join reads the
// newest message before it (never a newer one: that one is still "in
// flight" in the modelled delay), the Stream hands it over with a later
// tick, and both count it (a silent input, whose sender has stopped, is
// not counted late: see kSilentTicks). Before that, a tick waits a little (realtimeWait,
// 0.5 ms from its trigger's arrival) for an input of its own tick (lag-0
// Join: the ESC's rotor feedback) or a due stream message (the predictor's
// command of k - 1), which are normally microseconds away; a lagged Join
// (the uplink) has its lag as slack and is not waited for. So a flight whose messages are all on time is
// the lockstep flight, tick for tick; a late one is handled the same way
// every time and shows in the counters. A watchdog input (watchdog())
// computes a tick of its own when the trigger has been silent for longer
// than its timeout (the ESC's failsafe).
//
// A node that is the clock (the simulator) does not run(): it asks ready()
// for its inputs of next() and calls advance() once it has integrated.
//
// Storage: each input keeps its messages in a ring of fixed capacity,
// slot = tick mod capacity, allocated at construction; nothing allocates per
// message (a value type that allocates, such as Eigen::VectorXd, reuses its
// slot's storage when the size stays the same).
#pragma once
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "kestrel_nodes/loop_timing.hpp"

namespace kestrel_nodes {

// One message of the fast loop as the inputs keep it: the tick it belongs
// to, its sim time, the wall-clock stamp of the sensor sample it derives
// from (origin_ns, CLOCK_MONOTONIC, carried by every fast message), when
// this node received it, and its decoded content.
template <typename T>
struct TickMessage {
  int64_t tick{-1};
  double t{0.0};
  int64_t origin_ns{0};
  int64_t received_ns{0};
  T value{};
};

// The stamp of the tick being computed: its trigger message's (or the
// watchdog input's) tick, time and origin; the node stamps its output with it.
struct TickStamp {
  int64_t tick{-1};
  double t{0.0};
  int64_t origin_ns{0};
  int64_t received_ns{0};
};

class TickScheduler;

namespace detail {

// What the scheduler asks of every input, whatever its type and role.
class InputBase {
 public:
  InputBase(const InputBase&) = delete;
  InputBase& operator=(const InputBase&) = delete;
  virtual ~InputBase() = default;
  // Lockstep: has what tick k needs.
  virtual bool ready(int64_t k) const = 0;
  // About to compute tick k: streams hand over what is due, inputs count
  // what is late (realtime).
  virtual void handOver(int64_t k) { (void)k; }
  // The oldest held tick at or after `from`, -1 if none.
  virtual int64_t oldestFrom(int64_t from) const = 0;
  virtual TickStamp stampAt(int64_t tick) const = 0;
  virtual TickStamp slotStampAt(int64_t tick) const { return stampAt(tick); }
  // The newest message's stamp (tick -1 before the first).
  virtual TickStamp newestStamp() const = 0;
  // Realtime: what tick k reads is due and not here, and worth waiting for
  // (an input of the tick itself or a stream, still sending).
  virtual bool waitingFor(int64_t k) const {
    (void)k;
    return false;
  }
  // Named by the link it comes from (receive.hpp), for the timing report.
  void setName(const std::string& name) { name_ = name; }
  const std::string& name() const { return name_; }
  // Messages that never came (gaps in the ticks received), and messages that
  // were not there when their tick was computed (realtime).
  int64_t lost() const { return lost_.load(std::memory_order_relaxed); }
  int64_t late() const { return late_.load(std::memory_order_relaxed); }
  // Messages refused for a tick that cannot be the sender's (see Input::keep).
  int64_t refusedTicks() const { return refused_ticks_.load(std::memory_order_relaxed); }
  // Realtime: messages dropped because their tick was already past (a
  // trigger older than the last computed tick, a stream message after its
  // tick was handed over). Lockstep: such a message is a resend request.
  int64_t stale() const { return stale_.load(std::memory_order_relaxed); }
  // Messages dropped by failure injection (Input::dropInjected).
  int64_t injected() const { return injected_.load(std::memory_order_relaxed); }

 protected:
  InputBase() = default;
  std::string name_{"input"};
  std::atomic<int64_t> lost_{0}, late_{0}, refused_ticks_{0}, stale_{0}, injected_{0};
};

}  // namespace detail

class TickScheduler {
 public:
  using Compute = std::function<void(int64_t tick, double t)>;
  // Messages each input holds (a message more than this many ticks ahead of
  // the oldest one it still needs overwrites it and is counted as lost).
  static constexpr int64_t kCapacity = 256;
  // An input whose newest message is this many ticks older than the tick
  // being computed is silent (its sender stopped): never waited for.
  static constexpr int64_t kSilentTicks = 100;
  // How far ahead a message's tick may be (Input::keep): lockstep, of the
  // node's next tick and of the input's newest (the chain runs in step, a
  // few ticks apart at most); realtime, of the input's newest by more than
  // the wall time between their origin stamps allows (the simulator runs
  // up to ~max_catch_up_ms of ticks back-to-back after a stall).
  static constexpr int64_t kFutureTicks = 100;
  static constexpr int64_t kRealtimeAheadTicks = 20;
  // An origin stamp (CLOCK_MONOTONIC of this host) later than now by this
  // much is refused: no sample comes from the future.
  static constexpr int64_t kOriginAheadNs = 1000000;

  explicit TickScheduler(bool lockstep, double dt = 0.001)
      : lockstep_(lockstep),
        dt_(dt),
        period_jitter_(&timing_.histogram("period_jitter_us", 1.0, 20000)),
        input_to_output_(&timing_.histogram("compute_us", 1.0, 20000)),
        computed_(&timing_.counter("ticks")),
        missed_(&timing_.counter("missed_ticks")),
        watchdog_ticks_(&timing_.counter("watchdog_ticks")) {}
  TickScheduler(const TickScheduler&) = delete;
  TickScheduler& operator=(const TickScheduler&) = delete;

  bool lockstep() const { return lockstep_; }
  // The next tick to compute (lockstep), one past the last computed (realtime).
  int64_t next() const { return next_; }
  // The tick being computed (inside compute): its trigger's stamp.
  const TickStamp& current() const { return current_; }
  // Timing and counters of this node's loop (loop_timing.hpp).
  LoopTiming& timing() { return timing_; }
  const LoopTiming& timing() const { return timing_; }

  // From the first tick at sim time >= t_s on, the loop thread counts its
  // heap allocations (alloc_counter.hpp; reported as `allocations`): the
  // proof that the 1 kHz path allocates nothing after start-up. Set from
  // kestrel/count_allocations_from_s by node_main.hpp's countAllocations()
  // (never by default), which hands in the counter's arm and count: the
  // counter lives in the executable (it replaces malloc there).
  void countAllocationsFrom(double t_s, void (*arm)(), uint64_t (*count)()) {
    count_allocations_from_s_ = t_s;
    alloc_arm_ = arm;
    alloc_count_ = count;
  }
  // Called with each tick's sim time (computeTick does; the clock node too).
  void armAllocationCount(double t);

  void onResend(std::function<void()> resend) { resend_ = std::move(resend); }
  void waitFor(std::function<bool(int64_t)> ready) { gates_.push_back(std::move(ready)); }
  // Realtime: when the newest message of `input` is more than timeout_s (sim
  // time) newer than the newest trigger message (or none came yet), its tick
  // is computed, once, with the newest messages.
  void watchdog(const detail::InputBase& input, double timeout_s) {
    watchdog_ = &input;
    watchdog_timeout_s_ = timeout_s;
  }

  // Computes every tick that is due (see the top of the file); then, in
  // lockstep, answers a resend request. Returns the number of ticks computed.
  int run(const Compute& compute);
  // Realtime: a tick whose own-tick input (a lag-0 Join) or due stream
  // message is not here yet waits for it up to wait_ns after its trigger
  // arrived, then goes on without it (late). 0: never waits.
  void realtimeWait(int64_t wait_ns) { realtime_wait_ns_ = wait_ns; }
  // After run(): when the node should poll until (CLOCK_MONOTONIC ns) for a
  // tick that waits; 0 when none waits.
  int64_t waitUntilNs() const { return wait_until_ns_; }

  // The loop's timing and every input's lost / late counts.
  void report(TimingReport& out) const;

  // Whether the node should wake when a message of `input` arrives: its
  // trigger always; another input only while the tick it is needed for
  // waits on it (lockstep: the trigger of next() is here, the input's
  // message is not; realtime: a tick waits for it, or the watchdog may fire
  // on it). Every subscribed socket is read at every wake-up anyway, so an
  // input that is not waited for is not missed, only collected with the next
  // trigger: one wake-up per tick instead of one per message.
  bool wakesFor(const detail::InputBase& input) const;

  // For the clock node: every input has what tick next() needs (lockstep;
  // always true in realtime).
  bool ready() const;
  // For the clock node: about to integrate tick next() (counts late inputs).
  void prepare() { handOver(next_); }
  // For the clock node: tick next() is done.
  void advance() { next_ += 1; }

 private:
  template <typename T>
  friend class Input;
  template <typename T>
  friend class Trigger;

  void add(detail::InputBase* in) { inputs_.push_back(in); }
  void requestResend() { resend_requested_ = true; }
  void handOver(int64_t k) {
    for (detail::InputBase* in : inputs_) in->handOver(k);
  }
  void computeTick(const Compute& compute, const TickStamp& stamp);

  bool lockstep_;
  double dt_;
  bool started_{false};  // the first tick is known
  int64_t next_{0};
  // Realtime: the tick after the last one computed from its trigger
  // message. A trigger message older than that is stale; one for a tick
  // the watchdog computed (it came after the watchdog input's message of
  // its tick) is kept though not computed: it shows the sender is back, so
  // the watchdog stands down, instead of every later message of a sender
  // that always comes second being dropped and the watchdog never letting go.
  int64_t trigger_next_{0};
  std::vector<detail::InputBase*> inputs_;
  const detail::InputBase* trigger_{nullptr};
  const detail::InputBase* watchdog_{nullptr};
  double watchdog_timeout_s_{0.0};
  std::vector<std::function<bool(int64_t)>> gates_;
  std::function<void()> resend_;
  bool resend_requested_{false};
  TickStamp current_;
  double count_allocations_from_s_{1e300};
  int64_t realtime_wait_ns_{500000};
  int64_t wait_until_ns_{0};
  int64_t waiting_tick_{-1};  // realtime: the tick that waits until wait_until_ns_
  bool counting_allocations_{false};
  void (*alloc_arm_)() = nullptr;
  uint64_t (*alloc_count_)() = nullptr;
  LoopTiming timing_;  // before the pointers into it
  Histogram* period_jitter_;    // |trigger arrival interval - dt| [us]
  Histogram* input_to_output_;  // trigger received -> tick computed (output sent) [us]
  std::atomic<int64_t>* computed_;
  std::atomic<int64_t>* missed_;  // realtime: trigger ticks never computed
  std::atomic<int64_t>* watchdog_ticks_;
};

// Messages kept by tick in a fixed ring, and the newest: what the three
// roles share.
template <typename T>
class Input : public detail::InputBase {
 public:
  const TickMessage<T>* at(int64_t tick) const {
    if (tick < 0) return nullptr;
    const TickMessage<T>& m = slots_[static_cast<size_t>(tick % TickScheduler::kCapacity)];
    return m.tick == tick ? &m : nullptr;
  }
  // Whether the message of `tick` was dropped by failure injection.
  bool lostAt(int64_t tick) const {
    return tick >= 0 && dropped_[static_cast<size_t>(tick % TickScheduler::kCapacity)].tick == tick;
  }
  // The last message kept (the senders send in tick order); null before the first.
  const TickMessage<T>* newest() const { return at(newest_tick_); }
  // The newest message of a tick at or before `tick`, null if none is held.
  const TickMessage<T>* newestUpTo(int64_t tick) const {
    if (newest_tick_ < 0) return nullptr;
    const int64_t from = tick < newest_tick_ ? tick : newest_tick_;
    for (int64_t j = from; j >= 0 && j > from - TickScheduler::kCapacity; --j)
      if (const TickMessage<T>* m = at(j)) return m;
    return nullptr;
  }
  // The first tick received (-1 before the first message).
  int64_t firstTick() const { return first_tick_; }
  // Whether a message of this input should wake the node (TickScheduler::wakesFor).
  bool wakesNode() const { return scheduler_.wakesFor(*this); }

 protected:
  explicit Input(TickScheduler& s)
      : scheduler_(s),
        slots_(static_cast<size_t>(TickScheduler::kCapacity)),
        dropped_(static_cast<size_t>(TickScheduler::kCapacity)) {
    s.add(this);
  }
  void keep(int64_t tick, double t, const T& v, int64_t origin_ns) {
    if (tick < 0) return;
    const int64_t now = monotonicNs();
    if (!plausible(tick, origin_ns, now)) {
      // A far-future tick would make the node wait for it (lockstep) or
      // drop every real message as older (realtime): refused and counted.
      LoopTiming::increment(this->refused_ticks_);
      return;
    }
    // One that fills a gap was counted lost when the gap opened: it came, late.
    if (tick < newest_tick_ && !at(tick) && !lostAt(tick) && lost() > 0) LoopTiming::increment(this->lost_, -1);
    TickMessage<T>& m = slots_[static_cast<size_t>(tick % TickScheduler::kCapacity)];
    m.tick = tick;
    m.t = t;
    m.origin_ns = origin_ns;
    m.received_ns = now;
    m.value = v;
    if (first_tick_ < 0) first_tick_ = tick;
    if (newest_tick_ >= 0 && tick > newest_tick_ + 1) {  // a gap: lost, but for what failure injection dropped
      int64_t gap = 0;
      for (int64_t j = newest_tick_ + 1; j < tick; ++j) gap += j > tick - TickScheduler::kCapacity && lostAt(j) ? 0 : 1;
      LoopTiming::increment(this->lost_, gap);
    }
    if (tick > newest_tick_) newest_tick_ = tick;
  }
  // Whether tick (with its origin stamp) can be the sender's next: see
  // TickScheduler::kFutureTicks. The first message is taken as it comes (a
  // node started late joins at the tick in flight).
  bool plausible(int64_t tick, int64_t origin_ns, int64_t now) const {
    if (origin_ns > 0 && origin_ns > now + TickScheduler::kOriginAheadNs) return false;
    if (newest_tick_ < 0 || tick <= newest_tick_) return true;
    if (scheduler_.lockstep())  // (the sender's newest tick may be one that was dropped)
      return tick <= std::max(newest_tick_, newest_dropped_) + TickScheduler::kFutureTicks ||
             (scheduler_.started_ && tick <= scheduler_.next() + TickScheduler::kFutureTicks);
    // Realtime: no further ahead than the wall time since the newest allows,
    // by the senders' origin stamps or by this node's own receive times (a
    // node stalled itself finds the ticks of its stall queued, all received
    // now).
    const TickMessage<T>* last = newest();
    if (!last) return true;
    const double ahead = static_cast<double>(tick - newest_tick_) - static_cast<double>(TickScheduler::kRealtimeAheadTicks);
    const double per_tick_ns = scheduler_.dt_ * 1e9;
    if (origin_ns > 0 && last->origin_ns > 0 && ahead <= static_cast<double>(origin_ns - last->origin_ns) / per_tick_ns)
      return true;
    return ahead <= static_cast<double>(now - last->received_ns) / per_tick_ns;
  }
  // Failure injection (docs/safety.md, "Link loss"): the message of `tick`
  // came and is dropped. In lockstep the tick does not wait for it (every
  // role reads the newest message before it, as for a late one in
  // realtime); in realtime it is simply not there. Counted (injected).
  // Kept apart from the messages (a ring of stamps), so that a long loss
  // never overwrites the newest message before it, which its ticks read.
  void dropInjected(int64_t tick, double t, int64_t origin_ns) {
    if (tick < 0 || at(tick) || lostAt(tick)) return;
    LoopTiming::increment(this->injected_);
    dropped_[static_cast<size_t>(tick % TickScheduler::kCapacity)] = TickStamp{tick, t, origin_ns, monotonicNs()};
    if (tick > newest_dropped_) newest_dropped_ = tick;
  }
  void requestResend() { scheduler_.requestResend(); }
  void countLate() { LoopTiming::increment(this->late_); }
  // The sender is up and has sent within the last 100 ticks before `tick`
  // (a silent sender, e.g. one that has ended, is not waited for).
  bool sending(int64_t tick) const {
    return first_tick_ >= 0 && tick >= first_tick_ && newest_tick_ > tick - TickScheduler::kSilentTicks;
  }

  int64_t oldestFrom(int64_t from) const override {
    if (newest_tick_ < from) return -1;
    const int64_t start = from > newest_tick_ - TickScheduler::kCapacity + 1 ? from : newest_tick_ - TickScheduler::kCapacity + 1;
    for (int64_t j = start; j <= newest_tick_; ++j)
      if (at(j)) return j;
    return -1;
  }
  TickStamp stampAt(int64_t tick) const override {
    const TickMessage<T>* m = at(tick);
    return m ? TickStamp{m->tick, m->t, m->origin_ns, m->received_ns} : TickStamp{};
  }
  TickStamp newestStamp() const override { return stampAt(newest_tick_); }
  // The stamp of `tick`'s message, also when it was dropped (lockstep: the
  // tick of a dropped trigger is computed with it).
  TickStamp slotStampAt(int64_t tick) const override {
    return lostAt(tick) ? dropped_[static_cast<size_t>(tick % TickScheduler::kCapacity)] : stampAt(tick);
  }

  TickScheduler& scheduler_;
  std::vector<TickMessage<T>> slots_;
  std::vector<TickStamp> dropped_;  // failure injection's dropped ticks, slot = tick mod capacity
  int64_t newest_dropped_{-1};
  int64_t newest_tick_{-1};
  int64_t first_tick_{-1};
};

// The input whose messages set the node's ticks (one per node).
template <typename T>
class Trigger : public Input<T> {
 public:
  explicit Trigger(TickScheduler& s) : Input<T>(s) { s.trigger_ = this; }
  void put(int64_t tick, double t, const T& v, int64_t origin_ns = 0) {
    const bool lockstep = this->scheduler_.lockstep();
    if (this->scheduler_.started_ && tick < (lockstep ? this->scheduler_.next() : this->scheduler_.trigger_next_)) {
      if (lockstep) this->requestResend();
      else LoopTiming::increment(this->stale_);
      return;
    }
    this->keep(tick, t, v, origin_ns);
  }
  void drop(int64_t tick, double t, int64_t origin_ns = 0) {
    if (this->scheduler_.started_ && tick < (this->scheduler_.lockstep() ? this->scheduler_.next() : this->scheduler_.trigger_next_))
      return;
    this->dropInjected(tick, t, origin_ns);
  }
  // The message tick k computes on: the one of tick k; when it is not there
  // (realtime: the watchdog computes a tick of its own; lockstep: it was
  // dropped by failure injection), the newest before it (null before the
  // first). m->tick != k says which.
  const TickMessage<T>* forTick(int64_t k) const {
    const TickMessage<T>* m = this->at(k);
    return m ? m : this->newestUpTo(k);
  }

 private:
  bool ready(int64_t k) const override { return this->at(k) != nullptr || this->lostAt(k); }
};

// An input a tick is computed with: the message of tick k - lag (see the
// top of the file for what stands in when it is missing).
template <typename T>
class Join : public Input<T> {
 public:
  explicit Join(TickScheduler& s, int64_t lag = 0) : Input<T>(s), lag_(lag) {}
  void put(int64_t tick, double t, const T& v, int64_t origin_ns = 0) {
    if (this->scheduler_.lockstep() && tick < this->scheduler_.next() - lag_) {
      if (lag_ == 0) this->requestResend();  // a lagged input repeats only because its sender was asked to
      return;
    }
    this->keep(tick, t, v, origin_ns);
  }
  void drop(int64_t tick, double t, int64_t origin_ns = 0) {
    if (this->scheduler_.lockstep() && tick < this->scheduler_.next() - lag_) return;
    this->dropInjected(tick, t, origin_ns);
  }
  int64_t lag() const { return lag_; }
  // The message tick k reads: that of tick k - lag when it is here, else the
  // newest before it (null when there is none).
  const TickMessage<T>* forTick(int64_t k) const { return this->newestUpTo(k - lag_); }

 private:
  bool ready(int64_t k) const override {
    const int64_t due = k - lag_;
    if (this->at(due) || this->lostAt(due)) return true;
    if (lag_ == 0 || this->firstTick() < 0) return false;
    return due < this->firstTick() || this->newest_tick_ > due;
  }
  void handOver(int64_t k) override {
    const int64_t due = k - lag_;
    if (!this->scheduler_.lockstep() && this->sending(due) && !this->at(due)) this->countLate();
  }
  // A lagged input has its lag as slack: never waited for.
  bool waitingFor(int64_t k) const override { return lag_ == 0 && this->sending(k) && !this->at(k); }
  int64_t lag_;
};

// Every message, once and in tick order, handed to `take` before the tick
// `lag` ticks after its own.
template <typename T>
class Stream : public Input<T> {
 public:
  using Take = std::function<void(const TickMessage<T>&)>;
  Stream(TickScheduler& s, int64_t lag, Take take) : Input<T>(s), lag_(lag), take_(std::move(take)) {}
  void put(int64_t tick, double t, const T& v, int64_t origin_ns = 0) {
    if (tick <= handed_until_) {  // a repeat of one already handed over, or too late
      if (!this->scheduler_.lockstep()) LoopTiming::increment(this->stale_);
      return;
    }
    this->keep(tick, t, v, origin_ns);
  }
  void drop(int64_t tick, double t, int64_t origin_ns = 0) {
    if (tick > handed_until_) this->dropInjected(tick, t, origin_ns);
  }
  // The tick of the last message handed over (-1 before the first).
  int64_t handedUntil() const { return handed_until_; }

 private:
  // Lockstep: k waits for the message of k - lag, unless a later one is
  // here (then that one was lost and will not come).
  bool ready(int64_t k) const override {
    const int64_t due = k - lag_;
    if (due < 0 || handed_until_ >= due) return true;
    return this->oldestFrom(handed_until_ + 1) > due || this->at(due) != nullptr || this->lostAt(due);
  }
  bool waitingFor(int64_t k) const override {
    const int64_t due = k - lag_;
    return this->sending(due) && handed_until_ < due && !this->at(due);
  }
  void handOver(int64_t k) override {
    const int64_t due = k - lag_;
    for (int64_t j = this->oldestFrom(handed_until_ + 1); j >= 0 && j <= due; j = this->oldestFrom(j + 1)) {
      handed_until_ = j;
      take_(*this->at(j));
    }
    if (this->lostAt(due) && handed_until_ < due) handed_until_ = due;  // dropped: nothing to hand over
    if (!this->scheduler_.lockstep() && this->sending(due) && handed_until_ < due) this->countLate();
  }

  int64_t lag_;
  Take take_;
  int64_t handed_until_{-1};
};

}  // namespace kestrel_nodes
