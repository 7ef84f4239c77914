// The radio uplink from the position controller (offboard) to the attitude
// controller (onboard), as a stage: the attitude setpoint issued at tick k
// reaches the vehicle at tick k + delay + j, j drawn uniformly from
// [0, jitter] ticks by a seeded source (common/delay_line.hpp), and the
// vehicle flies the newest setpoint that has arrived (an overtaken one is
// discarded). The in-process chain and the attitude node push through the
// same stage once per tick, so both see the same arrivals from the same
// jitter stream.
#pragma once
#include <cstdint>

#include "kestrel/common/delay_line.hpp"
#include "kestrel/common/loop_messages.hpp"

namespace kestrel {

class UplinkDelay {
 public:
  // delay_s, jitter_s: the configured latency and its jitter width [s]
  // (ChainConfig::uplink_delay_s, uplink_jitter_s), dt the tick [s].
  UplinkDelay(double delay_s, double jitter_s, uint64_t jitter_seed, double dt);

  // The setpoint issued this tick in; the one the vehicle holds after this
  // tick's arrivals out (a disarmed default until the first arrives).
  const AttitudeSetpoint& push(const AttitudeSetpoint& issued) { return line_.push(issued); }

  size_t delayTicks() const { return line_.delay(); }
  size_t jitterTicks() const { return line_.jitter(); }
  // Setpoints discarded because a newer one had arrived first.
  int64_t overtaken() const { return line_.overtaken(); }

 private:
  DelayLine<AttitudeSetpoint> line_;
};

}  // namespace kestrel
