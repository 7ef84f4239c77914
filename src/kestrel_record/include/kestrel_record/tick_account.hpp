// What one link's ticks say about its log: every fast link carries one
// message a tick, so between its first and last tick a missing tick is a
// lost message, a tick seen again a duplicate (a lockstep resend, or a
// datagram delivered twice), one older than a tick already seen arrived
// out of order.
#pragma once
#include <cstdint>
#include <unordered_set>

namespace kestrel_record {

class TickAccount {
 public:
  // One message of tick `tick`, in log order.
  void add(int64_t tick);

  int64_t messages() const { return messages_; }
  int64_t firstTick() const { return first_; }  // the lowest (0 when none)
  int64_t lastTick() const { return last_; }    // the highest (0 when none)
  // Ticks in [first, last] with no message.
  int64_t lost() const;
  // Messages whose tick had been seen before.
  int64_t duplicated() const { return duplicated_; }
  // Messages of a new tick lower than one seen before them.
  int64_t outOfOrder() const { return out_of_order_; }

 private:
  std::unordered_set<int64_t> seen_;
  int64_t messages_{0}, first_{0}, last_{0}, duplicated_{0}, out_of_order_{0};
};

}  // namespace kestrel_record
