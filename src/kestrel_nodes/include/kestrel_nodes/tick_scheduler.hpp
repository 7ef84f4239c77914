// When a node computes a tick, in both time modes (README "Two time modes,
// one code path"). No ROS, no LCM: the node hands each decoded message to
// one of its inputs and calls run() after every poll of the bus.
//
// Lockstep: tick k is computed once every input has what tick k needs, in
// tick order, each tick once:
//   Trigger<T>  the message of tick k (the first to arrive fixes the first
//               tick, so a node started late joins at the tick in flight);
//   Join<T>     the message of tick k;
//   Stream<T>   every message up to tick k - lag, each handed to the node
//               once and in tick order before tick k (the predictor's
//               command history: lag 1);
//   waitFor()   a condition of the node's own (the predictor's telemetry
//               link holding the IMU sample due at k).
// Resend: a Trigger or Join message for a tick already computed means its
// sender did not get this node's output for that tick (the simulator repeats
// a tick whose motor command did not come back); run() then calls the resend
// action once, which repeats the node's last output. Stream messages for a
// tick already handed over are dropped silently.
//
// Realtime (event-driven, the newest input wins): every Trigger message
// computes its tick once, in tick order (one older than the last computed is
// dropped); a Join reads its newest message, whatever its tick; a Stream
// hands over every message as it comes, in order. A watchdog input
// (watchdog()) computes a tick of its own when the trigger has been silent
// for longer than its timeout (the ESC's failsafe).
//
// A node that is the clock (the simulator) does not run(): it asks ready()
// for its inputs of next() and calls advance() once it has integrated.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace kestrel_nodes {

// One message of the fast loop as the inputs keep it: the tick it belongs
// to, its sim time and its decoded content.
template <typename T>
struct TickMessage {
  int64_t tick{-1};
  double t{0.0};
  T value{};
};

class TickScheduler;
template <typename T>
class Trigger;
template <typename T>
class Join;
template <typename T>
class Stream;

namespace detail {

// What the scheduler asks of every input, whatever its type and role.
class InputBase {
 public:
  InputBase(const InputBase&) = delete;
  InputBase& operator=(const InputBase&) = delete;
  virtual ~InputBase() = default;
  // Lockstep: has what tick k needs.
  virtual bool ready(int64_t k) const = 0;
  // Lockstep: about to compute tick k (streams hand over what is due);
  // realtime: k is the largest tick (everything is due).
  virtual void handOver(int64_t k) { (void)k; }
  // Tick k is computed: forget what only it needed.
  virtual void computed(int64_t k) = 0;
  // The oldest tick held (not yet computed), if any, and its sim time.
  virtual std::optional<int64_t> oldestTick() const = 0;
  virtual double timeAt(int64_t tick) const = 0;
  // The newest message's tick and sim time, if any came.
  virtual std::optional<std::pair<int64_t, double>> newestStamp() const = 0;

 protected:
  InputBase() = default;
};

}  // namespace detail

class TickScheduler {
 public:
  // compute(tick, t): t is the sim time of the message that triggered the
  // tick (the trigger's, or the watchdog input's).
  using Compute = std::function<void(int64_t tick, double t)>;

  explicit TickScheduler(bool lockstep) : lockstep_(lockstep) {}
  TickScheduler(const TickScheduler&) = delete;
  TickScheduler& operator=(const TickScheduler&) = delete;

  bool lockstep() const { return lockstep_; }
  // The next tick to compute (lockstep), one past the last computed (realtime).
  int64_t next() const { return next_; }

  // What repeats the node's last output when a sender asks for it (lockstep).
  void onResend(std::function<void()> resend) { resend_ = std::move(resend); }
  // Lockstep: tick k also waits until ready(k) holds.
  void waitFor(std::function<bool(int64_t)> ready) { gates_.push_back(std::move(ready)); }
  // Realtime: when the newest message of `input` is more than timeout_s (sim
  // time) newer than the newest trigger message (or none came yet), its tick
  // is computed, once, with the newest messages.
  template <typename T>
  void watchdog(const Join<T>& input, double timeout_s) {
    watchdog_ = &input;
    watchdog_timeout_s_ = timeout_s;
  }

  // Computes every tick that is due (see the top of the file); then, in
  // lockstep, answers a resend request. Returns the number of ticks computed.
  int run(const Compute& compute);

  // For the clock node: every input has what tick next() needs (lockstep;
  // always true in realtime).
  bool ready() const;
  // For the clock node: tick next() is done.
  void advance();

 private:
  template <typename T>
  friend class Input;
  template <typename T>
  friend class Trigger;

  void add(detail::InputBase* in) { inputs_.push_back(in); }
  void requestResend() { resend_requested_ = true; }
  void finish(int64_t k);

  bool lockstep_;
  bool started_{false};  // lockstep: the first tick is known
  int64_t next_{0};
  std::vector<detail::InputBase*> inputs_;
  const detail::InputBase* trigger_{nullptr};
  const detail::InputBase* watchdog_{nullptr};
  double watchdog_timeout_s_{0.0};
  std::vector<std::function<bool(int64_t)>> gates_;
  std::function<void()> resend_;
  bool resend_requested_{false};
};

// Messages kept by tick, and the newest: what the three roles share.
template <typename T>
class Input : public detail::InputBase {
 public:
  const TickMessage<T>* at(int64_t tick) const {
    auto it = by_tick_.find(tick);
    return it == by_tick_.end() ? nullptr : &it->second;
  }
  // The last message kept (the senders send in tick order), kept after its
  // tick is computed; null before the first.
  const TickMessage<T>* newest() const { return newest_ ? &*newest_ : nullptr; }

 protected:
  explicit Input(TickScheduler& s) : scheduler_(s) { s.add(this); }
  void keep(int64_t tick, double t, const T& v) {
    TickMessage<T>& m = by_tick_[tick];
    m.tick = tick;
    m.t = t;
    m.value = v;
    keepNewest(tick, t, v);
  }
  void keepNewest(int64_t tick, double t, const T& v) {
    if (!newest_) newest_.emplace();
    newest_->tick = tick;
    newest_->t = t;
    newest_->value = v;
  }
  void dropBefore(int64_t tick) { by_tick_.erase(by_tick_.begin(), by_tick_.lower_bound(tick)); }
  void requestResend() { scheduler_.requestResend(); }

  std::optional<int64_t> oldestTick() const override {
    if (by_tick_.empty()) return std::nullopt;
    return by_tick_.begin()->first;
  }
  double timeAt(int64_t tick) const override { return at(tick)->t; }
  std::optional<std::pair<int64_t, double>> newestStamp() const override {
    if (!newest_) return std::nullopt;
    return std::make_pair(newest_->tick, newest_->t);
  }

  TickScheduler& scheduler_;
  std::map<int64_t, TickMessage<T>> by_tick_;
  std::optional<TickMessage<T>> newest_;
};

// The input whose messages set the node's ticks (one per node).
template <typename T>
class Trigger : public Input<T> {
 public:
  explicit Trigger(TickScheduler& s) : Input<T>(s) { s.trigger_ = this; }
  void put(int64_t tick, double t, const T& v) {
    if (tick < this->scheduler_.next()) {
      if (this->scheduler_.lockstep()) this->requestResend();
      return;
    }
    this->keep(tick, t, v);
  }
  // The message tick k computes on: the one of tick k; in realtime, when
  // the watchdog computes a tick of its own, the newest (null before the
  // first).
  const TickMessage<T>* forTick(int64_t k) const {
    const TickMessage<T>* m = this->at(k);
    return m || this->scheduler_.lockstep() ? m : this->newest();
  }

 private:
  bool ready(int64_t k) const override { return this->at(k) != nullptr; }
  void computed(int64_t k) override { this->dropBefore(k + 1); }
};

// An input a tick is computed with: in lockstep the message of the tick, in
// realtime the newest.
template <typename T>
class Join : public Input<T> {
 public:
  explicit Join(TickScheduler& s) : Input<T>(s) {}
  void put(int64_t tick, double t, const T& v) {
    if (!this->scheduler_.lockstep()) {
      this->keepNewest(tick, t, v);
      return;
    }
    if (tick < this->scheduler_.next()) {
      this->requestResend();
      return;
    }
    this->keep(tick, t, v);
  }
  // Lockstep: the message of tick k (there once ready); realtime: the
  // newest (null before the first).
  const TickMessage<T>* forTick(int64_t k) const {
    return this->scheduler_.lockstep() ? this->at(k) : this->newest();
  }

 private:
  bool ready(int64_t k) const override { return this->at(k) != nullptr; }
  void computed(int64_t k) override {
    if (this->scheduler_.lockstep()) this->dropBefore(k + 1);
  }
};

// Every message, once and in tick order, handed to `take` `lag` ticks after
// its own (lockstep) or as it comes (realtime).
template <typename T>
class Stream : public Input<T> {
 public:
  using Take = std::function<void(const TickMessage<T>&)>;
  Stream(TickScheduler& s, int64_t lag, Take take) : Input<T>(s), lag_(lag), take_(std::move(take)) {}
  void put(int64_t tick, double t, const T& v) {
    if (tick <= handed_until_) return;  // a repeat of one already handed over
    this->keep(tick, t, v);
  }
  // The tick of the last message handed over (-1 before the first).
  int64_t handedUntil() const { return handed_until_; }

 private:
  // Lockstep: k waits for the message of k - lag, unless a later one is
  // here (then that one was lost and will not come).
  bool ready(int64_t k) const override {
    const int64_t due = k - lag_;
    if (due < 0 || handed_until_ >= due) return true;
    return !this->by_tick_.empty() && this->by_tick_.begin()->first > due;
  }
  void handOver(int64_t k) override {
    const int64_t due = this->scheduler_.lockstep() ? k - lag_ : std::numeric_limits<int64_t>::max();
    while (!this->by_tick_.empty() && this->by_tick_.begin()->first <= due) {
      auto first = this->by_tick_.begin();
      handed_until_ = first->first;
      take_(first->second);
      this->by_tick_.erase(first);
    }
  }
  void computed(int64_t) override {}

  int64_t lag_;
  Take take_;
  int64_t handed_until_{-1};
};

}  // namespace kestrel_nodes
