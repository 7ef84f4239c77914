// Inputs of one lockstep node kept by tick until every input for a tick is
// there. Messages for ticks already computed mark a resend request (the
// simulator repeats a tick when its motor command did not come back).
#pragma once
#include <cstdint>
#include <map>

namespace kestrel_nodes {

template <typename Msg>
class TickQueue {
 public:
  void put(const Msg& m, int64_t next_to_compute) {
    if (m.tick < next_to_compute) {
      resend_ = true;
      return;
    }
    queue_[m.tick] = m;
    latest_ = m;
    have_latest_ = true;
  }
  const Msg* at(int64_t tick) const {
    auto it = queue_.find(tick);
    return it == queue_.end() ? nullptr : &it->second;
  }
  void dropBefore(int64_t tick) { queue_.erase(queue_.begin(), queue_.lower_bound(tick)); }
  bool empty() const { return queue_.empty(); }
  int64_t firstTick() const { return queue_.begin()->first; }
  const Msg* latest() const { return have_latest_ ? &latest_ : nullptr; }
  bool takeResendRequest() {
    const bool r = resend_;
    resend_ = false;
    return r;
  }

 private:
  std::map<int64_t, Msg> queue_;
  Msg latest_{};
  bool have_latest_{false};
  bool resend_{false};
};

}  // namespace kestrel_nodes
