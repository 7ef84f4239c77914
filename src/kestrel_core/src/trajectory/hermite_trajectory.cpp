#include "kestrel/trajectory/hermite_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kestrel/common/euler_angles.hpp"
#include "kestrel/trajectory/piecewise_flat_output.hpp"
#include "kestrel/trajectory/polynomial_trajectories.hpp"

namespace kestrel {

namespace {

std::string field(size_t i, const char* name) { return "points[" + std::to_string(i) + "]." + name; }

// The indices as the caller knows them: with the start put in front
// (index_offset 1), knot i is the caller's point i - 1.
void validatePoints(const std::vector<TimedPoint>& p, size_t index_offset, ParamCheck& check) {
  if (p.size() > HermiteTrajectory::kMaxPoints) {
    check.fail("points", "at most " + std::to_string(HermiteTrajectory::kMaxPoints) + " points (got " +
                             std::to_string(p.size()) + ")");
    return;  // nothing else is looked at: a huge request costs no more than this
  }
  if (p.size() < 2) {
    check.fail("points", "needs at least 2 points, or one with time_from_start > 0 (got " + std::to_string(p.size()) + ")");
    return;
  }
  for (size_t i = index_offset; i < p.size(); ++i) {  // before index_offset: the start (the supervisor's goal)
    const size_t n = i - index_offset;
    check.finite(field(n, "time_from_start"), p[i].time);
    check.finite(field(n, "position"), p[i].position);
    check.finite(field(n, "velocity"), p[i].velocity);
    check.finite(field(n, "acceleration"), p[i].acceleration);
    check.finite(field(n, "yaw"), p[i].yaw);
    check.finite(field(n, "yaw_rate"), p[i].yaw_rate);
    check.finite(field(n, "yaw_acceleration"), p[i].yaw_acceleration);
  }
  for (size_t i = 0; i < index_offset; ++i)
    if (!p[i].position.allFinite() || !p[i].velocity.allFinite() || !p[i].acceleration.allFinite() ||
        !std::isfinite(p[i].yaw) || !std::isfinite(p[i].yaw_rate) || !std::isfinite(p[i].yaw_acceleration))
      check.fail("start", "the plan's start (the current goal or reference) is not finite");
  if (!check.ok()) return;
  if (p.front().time != 0.0) check.fail(field(0, "time_from_start"), "the first point must be at 0 s");
  for (size_t i = 1; i < p.size(); ++i)
    if (!(p[i].time > p[i - 1].time))
      check.fail(field(i - index_offset, "time_from_start"),
                 "must be strictly increasing: " + std::to_string(p[i].time) + " s is not after " +
                     std::to_string(p[i - 1].time) + " s");
  if (p.back().time > HermiteTrajectory::kMaxDuration)
    check.fail(field(p.size() - 1 - index_offset, "time_from_start"),
               "at most " + std::to_string(HermiteTrajectory::kMaxDuration) + " s (got " + std::to_string(p.back().time) +
                   " s)");
  const TimedPoint& last = p.back();
  if (!last.velocity.isZero(0.0) || !last.acceleration.isZero(0.0) || last.yaw_rate != 0.0 ||
      last.yaw_acceleration != 0.0)
    check.fail(field(p.size() - 1 - index_offset, "velocity"),
               "the last point must be at rest (velocity, acceleration, yaw rate and yaw acceleration zero): the "
               "vehicle holds it when the trajectory ends");
}

}  // namespace

void HermiteTrajectory::validate(const std::vector<TimedPoint>& points, ParamCheck& check) {
  validatePoints(points, 0, check);
}

HermiteTrajectory::HermiteTrajectory(const std::vector<TimedPoint>& p) {
  ParamCheck check;
  validate(p, check);
  if (!check.ok()) throw std::invalid_argument("waypoint trajectory: " + check.summary());
  knots_.reserve(p.size());
  for (const TimedPoint& k : p) knots_.push_back(k.time);
  double yaw = p.front().yaw;
  for (size_t s = 0; s + 1 < p.size(); ++s) {
    const TimedPoint &a = p[s], &b = p[s + 1];
    const double T = b.time - a.time;
    for (int i = 0; i < 3; ++i)
      pieces_[i].emplace_back(QuinticTrajectory::coefficients(a.position[i], a.velocity[i], a.acceleration[i],
                                                              b.position[i], b.velocity[i], b.acceleration[i], T));
    const double next = yaw + wrapAngle(b.yaw - yaw);  // the short way round
    yaw_.emplace_back(QuinticTrajectory::coefficients(yaw, a.yaw_rate, a.yaw_acceleration, next, b.yaw_rate,
                                                      b.yaw_acceleration, T));
    yaw = next;
  }
}

FlatReference HermiteTrajectory::at(double t) const { return samplePieces(knots_, pieces_, yaw_, t); }

std::shared_ptr<const HermiteTrajectory> planThrough(const TimedPoint& start, const std::vector<TimedPoint>& points,
                                                     ParamCheck& check) {
  if (points.empty()) {
    check.fail("points", "needs at least one point (got 0)");
    return nullptr;
  }
  if (points.size() > HermiteTrajectory::kMaxPoints) {
    validatePoints(points, 0, check);
    return nullptr;
  }
  std::vector<TimedPoint> knots;
  size_t offset = 0;
  if (std::isfinite(points.front().time) && points.front().time > 0.0) {
    TimedPoint s = start;
    s.time = 0.0;
    knots.push_back(s);
    offset = 1;
  } else if (points.size() == 1) {
    check.fail("points[0].time_from_start", "a single point needs time_from_start > 0 (at 0 s it is a go-to)");
    return nullptr;
  }
  knots.insert(knots.end(), points.begin(), points.end());
  validatePoints(knots, offset, check);
  if (!check.ok()) return nullptr;
  return std::make_shared<HermiteTrajectory>(knots);
}

}  // namespace kestrel
