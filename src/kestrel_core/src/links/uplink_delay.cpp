#include "kestrel/links/uplink_delay.hpp"

#include "kestrel/links/link_ticks.hpp"

namespace kestrel {

UplinkDelay::UplinkDelay(double delay_s, double jitter_s, uint64_t jitter_seed, double dt)
    : line_(static_cast<size_t>(linkTicks(delay_s, dt)), AttitudeSetpoint{}, static_cast<size_t>(linkTicks(jitter_s, dt)),
            jitter_seed) {}

}  // namespace kestrel
