// A link's latency in whole simulation ticks: the links are modelled in sim
// time (never left to scheduling), one tick being the simulator's step.
#pragma once
#include <cstdint>

namespace kestrel {

// delay_s / dt rounded to the nearest tick.
int64_t linkTicks(double delay_s, double dt);

}  // namespace kestrel
