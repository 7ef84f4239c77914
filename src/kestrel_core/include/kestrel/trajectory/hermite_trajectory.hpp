// A trajectory through timed points (a RotorS-style MultiDOFJointTrajectory:
// position, velocity, acceleration and yaw at each time_from_start), as
// piecewise quintic Hermite segments: between two consecutive points each
// axis is the fifth-order polynomial that meets position, velocity and
// acceleration at both ends ([me425_hw2] eq. 8-9), so the whole curve passes
// through every point at its time and is continuous in position, velocity
// and acceleration at every knot (C^2; jerk and snap may jump there). Yaw
// likewise, with the yaw rate and yaw acceleration of the points, each point
// reached the short way round from the one before. Every segment is built
// on its own (no solve across segments): O(points), a long list costs no
// more per point than a short one.
//
// A point list whose first time_from_start is > 0 starts from where the
// vehicle's plan is now (the supervisor's planStart(): the current goal at
// rest, or the reference in progress) at time 0: planThrough() puts that
// point in front. The last point must be at rest (velocity and acceleration zero):
// the supervisor holds it when the trajectory ends.
#pragma once
#include <memory>
#include <vector>

#include "kestrel/common/param_check.hpp"
#include "kestrel/common/polynomial.hpp"
#include "kestrel/trajectory/trajectory.hpp"

namespace kestrel {

struct TimedPoint {
  double time{0.0};  // [s] since the trajectory's start (time_from_start)
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};
  double yaw{0.0}, yaw_rate{0.0}, yaw_acceleration{0.0};
};

class HermiteTrajectory : public Trajectory {
 public:
  // At most this many points (the envelope check samples the whole length
  // every 10 ms before it is accepted; each segment is a few microseconds).
  static constexpr size_t kMaxPoints = 1000;
  static constexpr double kMaxDuration = 3600.0;  // [s]
  // The knots as given: at least 2, the first at time 0, times strictly
  // increasing, every value finite, the last at rest. Errors name the field
  // as points[i].<field> (i: the index in `points`).
  static void validate(const std::vector<TimedPoint>& points, ParamCheck& check);

  // std::invalid_argument (with validate()'s summary) when not valid.
  explicit HermiteTrajectory(const std::vector<TimedPoint>& points);
  FlatReference at(double t) const override;
  double duration() const override { return knots_.back(); }
  const char* name() const override { return "waypoints"; }
  size_t segments() const { return knots_.size() - 1; }

 private:
  std::vector<double> knots_;               // knot times, knots_[0] = 0
  std::vector<Polynomial> pieces_[3], yaw_;  // per segment, in local time
};

// The trajectory a point list asks for, starting from `start` (the current
// goal and its yaw, or the reference in progress): points whose first time
// is > 0 get `start` (with its velocity and acceleration) put in front at
// time 0; a first point at time 0 is the start itself (the
// supervisor checks it is near the goal). Null with `check` holding the
// reasons when the list is not valid; field names are the caller's indices.
// A single point at time 0 is not a trajectory (a go-to): refused here.
std::shared_ptr<const HermiteTrajectory> planThrough(const TimedPoint& start, const std::vector<TimedPoint>& points,
                                                     ParamCheck& check);

}  // namespace kestrel
