// The measured total loop latency (issue 16 item 5): the time from a command
// leaving the position controller to the motion-capture measurement of its
// effect arriving back, as the sum of the two delays, each read off time
// stamps instead of fitted to the vehicle's response:
//
//   uplink delay       the vehicle echoes, in the telemetry it sends down,
//                      the issue stamp of the attitude setpoint it flies at
//                      each onboard tick (UplinkEcho). An echo at onboard
//                      time t_j of a setpoint issued at s_j gives
//                      t_j - s_j >= the uplink delay, equal at the tick the
//                      setpoint arrived; a command held between position
//                      updates (or a late one standing in, realtime) is
//                      older. The uplink delay is the minimum over the
//                      window: exact to the tick once one setpoint in the
//                      window was flown the tick it arrived (every one when
//                      the position loop restamps its held command, one per
//                      position update otherwise).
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
  bool uplinkDelay(double& delay_s) const;       // min over the window [s]
  bool measurementDelay(double& delay_s) const;  // mean over the window [s]

 private:
  struct Sample {
    double t;      // flown (echo) or arrival (measurement) time [s]
    double delay;  // [s]
  };
  LatencyEstimatorParams p_;
  // Echoes: a monotonic queue (delays increasing from the front), so the
  // front is the window's minimum.
  RingDeque<Sample> echo_min_;
  // Measurements in the window, in arrival order.
  RingDeque<Sample> measured_;
};

}  // namespace kestrel
