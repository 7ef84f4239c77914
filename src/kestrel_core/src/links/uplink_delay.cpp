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

double meanFlownTransit(double delay_s, double jitter_s, uint64_t jitter_seed, double dt, int ticks) {
  UplinkDelay link(delay_s, jitter_s, jitter_seed, dt);
  double last = -1.0, sum = 0.0;
  int flown = 0;
  for (int k = 0; k < ticks; ++k) {
    AttitudeSetpoint sp;
    sp.stamp = k * dt;
    link.push(sp);
    const UplinkEcho e = link.echo(k * dt);
    if (!e.valid || e.stamp == last) continue;
    last = e.stamp;
    sum += e.t - e.stamp;
    ++flown;
  }
  return flown > 0 ? sum / flown : delay_s;
}

}  // namespace kestrel
