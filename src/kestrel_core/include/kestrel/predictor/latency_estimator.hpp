// The measured total loop latency (issue 16 item 5): the time from a command
// leaving the position controller to the motion-capture measurement of its
// effect arriving back, as the sum of the two delays, each read off time
// stamps instead of fitted to the vehicle's response:
//
//   uplink delay       the vehicle echoes, in the telemetry it sends down,
//                      the issue stamp of the attitude setpoint it flies at
//                      each onboard tick (UplinkEcho). The first tick that
//                      flies a setpoint (its stamp not seen before) is the
//                      tick it arrived: there t_j - s_j is that setpoint's
//                      transit. The uplink delay is the mean transit of the
//                      setpoints flown in the window. A command held between
//                      position updates ages but is counted once, at its
//                      arrival. On a jittery link a setpoint overtaken by a
//                      newer one is never flown (the vehicle discards it), so
//                      this is the delay of the commands that act, shorter
//                      than the mean over all packets: uniform 0-10 ms jitter
//                      on a 20 ms link reads 22.85 ms, not 25 ms
//                      (docs/latency.md).
//   measurement delay  each motion-capture sample carries the time its pose
//                      was true and arrives at a known tick: arrival - stamp,
//                      directly. Every sample arrives (the predictor slots a
//                      late one in), so the mean over the window is the mean
//                      delay the predictor fuses with, jitter included; a
//                      minimum would read the jitter-free floor.
//
// Windows: the last window_s of each stream, up to its newest sample, so a
// lost echo or motion-capture link leaves the last good figure standing;
// before a stream's first sample (or a valid echo) there is no estimate.
// An echo that is not valid (no setpoint has reached the vehicle yet) or
// younger than zero is not used. Sized at construction: no allocation per
// sample.
#pragma once
#include <cmath>
#include <cstddef>

#include "kestrel/common/loop_messages.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/ring_deque.hpp"

namespace kestrel {

struct LatencyEstimatorParams {
  double dt{0.001};        // the tick [s]
  double window_s{1.0};    // sliding window of both streams [s]
  void validate(ParamCheck& check) const;
};

class LatencyEstimator {
 public:
  explicit LatencyEstimator(const LatencyEstimatorParams& p);

  // The vehicle's echo of one onboard tick, as the telemetry brings it (in
  // the order of its ticks).
  void addEcho(const UplinkEcho& e);
  // A pose measurement: when it arrived, and its time stamp (when the pose
  // was true). Arrival times do not decrease.
  void addMeasurement(double arrival_time, double stamp);

  // Total latency = uplink + measurement delay [s]; false while either is
  // unknown.
  bool estimate(double& delay_s) const;
  bool uplinkDelay(double& delay_s) const;       // mean transit of the setpoints flown in the window [s]
  bool measurementDelay(double& delay_s) const;  // mean over the window [s]

  struct Sample {
    double t;      // flown (echo) or arrival (measurement) time [s]
    double delay;  // [s]
  };

 private:
  LatencyEstimatorParams p_;
  // Setpoints flown in the window: the tick each was first flown, its transit.
  RingDeque<Sample> flown_;
  double last_echo_stamp_{std::nan("")};  // the newest setpoint seen flying
  // Measurements in the window, in arrival order.
  RingDeque<Sample> measured_;
};

}  // namespace kestrel
