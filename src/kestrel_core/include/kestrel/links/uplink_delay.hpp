// The radio uplink from the position controller (offboard) to the attitude
// controller (onboard), as a stage: the attitude setpoint issued at tick k
// reaches the vehicle at tick k + delay + j, j drawn uniformly from
// [0, jitter] ticks by a seeded source (common/delay_line.hpp), and the
// vehicle flies the newest setpoint that has arrived (an overtaken one is
// discarded). The in-process chain and the attitude node push through the
// same stage once per tick, so both see the same arrivals from the same
// jitter stream.
//
// Received late: the stage can take the setpoint `lag` ticks after it was
// issued (0 <= lag <= delay), the rest of the delay being modelled in the
// line. The attitude node uses lag = delay: at tick k it needs only the
// setpoint of tick k - delay, which in realtime gives the position
// controller `delay` ticks to deliver it, and in lockstep lets the onboard
// loop run without waiting for the offboard one. The first `lag` ticks,
// before any setpoint can have been issued that long ago, push nothing
// (hold()); the arrivals are then those of the lag-0 stage, tick for tick:
// setpoint j is the line's push j and arrives at j + delay + its jitter.
#pragma once
#include <cstdint>

#include "kestrel/common/delay_line.hpp"
#include "kestrel/common/loop_messages.hpp"

namespace kestrel {

// The mean transit [s] of the setpoints that such a link delivers and the
// vehicle flies, over `ticks` ticks of one setpoint per tick: each taken on
// the first tick the vehicle holds it. With jitter an overtaken setpoint is
// never flown, so this is less than delay_s + jitter_s / 2, the mean over
// every packet; without jitter it is delay_s (whole ticks). A link of its
// own (same seed), so the chain's is untouched.
double meanFlownTransit(double delay_s, double jitter_s, uint64_t jitter_seed, double dt, int ticks);

class UplinkDelay {
 public:
  // delay_s, jitter_s: the configured latency and its jitter width [s]
  // (ChainConfig::uplink_delay_s, uplink_jitter_s), dt the tick [s].
  UplinkDelay(double delay_s, double jitter_s, uint64_t jitter_seed, double dt, size_t lag_ticks = 0);

  // The setpoint issued this tick in; the one the vehicle holds after this
  // tick's arrivals out (a disarmed default until the first arrives).
  // With a lag: the setpoint issued `lag` ticks ago in.
  const AttitudeSetpoint& push(const AttitudeSetpoint& issued) { return line_.push(issued); }
  // A tick with nothing to push (with a lag, the first `lag` ticks): what the
  // vehicle holds before the first arrival.
  const AttitudeSetpoint& hold() const { return none_; }

  // The vehicle's echo of the setpoint it flies at time t (after this
  // tick's push or hold): its issue stamp, valid once one has arrived
  // (before that it flies the disarmed default, which nobody issued).
  UplinkEcho echo(double t) const { return UplinkEcho{t, line_.holdsArrival(), line_.held().stamp}; }

  // The ticks between issue and push (the constructor's lag_ticks).
  size_t lagTicks() const { return lag_; }
  size_t delayTicks() const { return line_.delay() + lag_; }
  size_t jitterTicks() const { return line_.jitter(); }
  // Setpoints discarded because a newer one had arrived first.
  int64_t overtaken() const { return line_.overtaken(); }

 private:
  size_t lag_;
  DelayLine<AttitudeSetpoint> line_;
  AttitudeSetpoint none_{};
};

}  // namespace kestrel
