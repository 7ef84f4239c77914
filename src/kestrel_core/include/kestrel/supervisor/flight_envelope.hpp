// The flight envelope: what a reference may ask of the vehicle. A
// trajectory is checked along its whole length before the supervisor
// accepts it, so a plan the vehicle cannot fly is refused with the limit it
// breaks and the time it breaks it, instead of being flown into the ground.
//
// The checks are on the reference's own feed-forward (differential flatness,
// [multicopter_tutorial]): the thrust vector it needs is f = a + g e3, so
//   collective acceleration |f|, tilt = angle(f, e3),
//   body rate (roll/pitch) = |j - (j . z) z| / |f| with z = f / |f|,
//   yaw rate from the reference's heading.
// Accelerations are checked against the position law's own limits (the law
// clips what it commands to them: a reference past them cannot be tracked),
// collective thrust against what the rotors give, speed, body rate and height
// against the supervisor's limits, every point against the geofence. The
// feedback needs headroom on top of the feed-forward: plan below the limits.
#pragma once
#include <Eigen/Core>

#include "kestrel/common/fixed_text.hpp"
#include "kestrel/trajectory/trajectory.hpp"

namespace kestrel {

struct FlightEnvelope {
  // The position law's (PdPositionParams) and the vehicle's.
  double max_horizontal_accel{6.0};  // [m/s^2]
  double max_up_accel{6.0};          // [m/s^2]
  double max_down_accel{5.0};        // [m/s^2]
  double max_tilt{0.6};              // [rad]
  double max_thrust_accel{1e9};      // all rotors at full thrust / mass [m/s^2]
  double gravity{9.81};
  // The supervisor's.
  double max_speed{1e9};             // [m/s]
  double max_body_rate{1e9};         // [rad/s]
  double min_height{-1e9};           // lowest z a reference may ask for [m] (ground + min_flight_height)
  Eigen::Vector3d fence_min{Eigen::Vector3d::Constant(-1e9)};
  Eigen::Vector3d fence_max{Eigen::Vector3d::Constant(1e9)};
};

// A verdict: ok, or the first limit broken, named with its value, the limit
// and the time ("horizontal acceleration 50.0 m/s^2 at t = 0.52 s exceeds
// position.max_horizontal_accel 6.0 m/s^2").
struct EnvelopeCheck {
  bool ok{true};
  FixedText<256> why;
  const Trajectory* checked{nullptr};  // what the verdict is about
};

// One reference point at time t of its trajectory.
EnvelopeCheck checkReference(const FlatReference& r, double t, const FlightEnvelope& e);

// Every `step` seconds of the trajectory and its end (finite duration only).
EnvelopeCheck checkTrajectory(const Trajectory& tr, const FlightEnvelope& e, double step = 0.01);

}  // namespace kestrel
