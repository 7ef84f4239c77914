#include "kestrel_record/tick_account.hpp"

namespace kestrel_record {

void TickAccount::add(int64_t tick) {
  const bool first_message = messages_ == 0;
  ++messages_;
  if (!seen_.insert(tick).second) {
    ++duplicated_;
    return;
  }
  if (first_message) {
    first_ = last_ = tick;
    return;
  }
  if (tick < last_) ++out_of_order_;
  if (tick < first_) first_ = tick;
  if (tick > last_) last_ = tick;
}

int64_t TickAccount::lost() const {
  if (messages_ == 0) return 0;
  return (last_ - first_ + 1) - static_cast<int64_t>(seen_.size());
}

}  // namespace kestrel_record
