#include "kestrel/links/uplink_delay.hpp"

#include "kestrel/links/link_ticks.hpp"

namespace kestrel {

namespace {
size_t lagWithin(size_t lag, double delay_s, double dt) {
  const size_t delay = static_cast<size_t>(linkTicks(delay_s, dt));
  return lag < delay ? lag : delay;
}
}  // namespace

UplinkDelay::UplinkDelay(double delay_s, double jitter_s, uint64_t jitter_seed, double dt, size_t lag_ticks)
    : lag_(lagWithin(lag_ticks, delay_s, dt)),
      line_(static_cast<size_t>(linkTicks(delay_s, dt)) - lag_, AttitudeSetpoint{},
            static_cast<size_t>(linkTicks(jitter_s, dt)), jitter_seed) {}

}  // namespace kestrel
