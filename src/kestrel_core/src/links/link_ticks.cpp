#include "kestrel/links/link_ticks.hpp"

#include <cmath>

namespace kestrel {

int64_t linkTicks(double delay_s, double dt) { return static_cast<int64_t>(std::llround(delay_s / dt)); }

}  // namespace kestrel
