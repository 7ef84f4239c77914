// HermiteTrajectory: the piecewise quintic Hermite curve through timed
// points (command/trajectory, the fly action). It passes through every
// point at its time with the point's velocity, acceleration, yaw, yaw rate
// and yaw acceleration; position, velocity and acceleration are continuous
// at every knot (from both sides); its derivatives agree with central
// differences; it holds the last point after its end; bad input is refused
// naming the field (points[i].<field>) and nothing is built.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "kestrel/common/euler_angles.hpp"
#include "kestrel/trajectory/hermite_trajectory.hpp"

namespace {

using Eigen::Vector3d;
using kestrel::HermiteTrajectory;
using kestrel::TimedPoint;

TimedPoint point(double t, const Vector3d& p, const Vector3d& v = Vector3d::Zero(), const Vector3d& a = Vector3d::Zero(),
                 double yaw = 0.0, double yaw_rate = 0.0) {
  TimedPoint k;
  k.time = t;
  k.position = p;
  k.velocity = v;
  k.acceleration = a;
  k.yaw = yaw;
  k.yaw_rate = yaw_rate;
  return k;
}

// Five points with velocities and accelerations at the interior ones, uneven
// times and a yaw that crosses +-pi (3.0 -> -3.0 is 0.28 rad the short way).
std::vector<TimedPoint> route() {
  return {point(0.0, {0, 0, 1}),
          point(1.5, {1.0, 0.2, 1.2}, {0.6, 0.3, 0.1}, {0.1, -0.2, 0.0}, 1.0, 0.4),
          point(2.3, {1.5, 1.0, 1.1}, {0.0, 0.8, -0.2}, {-0.5, 0.0, 0.3}, 3.0, 0.1),
          point(4.0, {0.5, 1.5, 1.4}, {-0.7, 0.0, 0.0}, {0.0, 0.2, -0.1}, -3.0, -0.2),
          point(5.0, {0.0, 1.0, 1.0}, Vector3d::Zero(), Vector3d::Zero(), -2.5)};
}

std::string errorsOf(const std::vector<TimedPoint>& p) {
  kestrel::ParamCheck c;
  HermiteTrajectory::validate(p, c);
  return c.summary();
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(HermiteTrajectory, PassesThroughEveryPointAtItsTimeWithItsDerivatives) {
  const std::vector<TimedPoint> p = route();
  const HermiteTrajectory h(p);
  EXPECT_EQ(h.segments(), 4u);
  EXPECT_DOUBLE_EQ(h.duration(), 5.0);
  for (size_t i = 0; i < p.size(); ++i) {
    const kestrel::FlatReference r = h.at(p[i].time);
    EXPECT_LT((r.position - p[i].position).norm(), 1e-9)
        << "point " << i << ": expected " << p[i].position.transpose() << ", got " << r.position.transpose();
    EXPECT_LT((r.velocity - p[i].velocity).norm(), 1e-9)
        << "point " << i << ": expected velocity " << p[i].velocity.transpose() << ", got " << r.velocity.transpose();
    if (i + 1 < p.size()) {  // the end holds at rest: its acceleration is the point's (zero) too
      EXPECT_LT((r.acceleration - p[i].acceleration).norm(), 1e-9)
          << "point " << i << ": expected acceleration " << p[i].acceleration.transpose() << ", got "
          << r.acceleration.transpose();
      EXPECT_NEAR(r.yaw_rate, p[i].yaw_rate, 1e-9) << "point " << i;
    }
    EXPECT_NEAR(kestrel::wrapAngle(r.yaw - p[i].yaw), 0.0, 1e-9) << "point " << i << ": yaw expected " << p[i].yaw
                                                                  << ", got " << r.yaw;
  }
}

TEST(HermiteTrajectory, ContinuousInPositionVelocityAccelerationAtTheKnots) {
  const std::vector<TimedPoint> p = route();
  const HermiteTrajectory h(p);
  const double e = 1e-7;
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const kestrel::FlatReference l = h.at(p[i].time - e), r = h.at(p[i].time + e);
    EXPECT_LT((l.position - r.position).norm(), 1e-6) << "position jumps at knot " << i;
    EXPECT_LT((l.velocity - r.velocity).norm(), 1e-5)
        << "velocity at knot " << i << ": left " << l.velocity.transpose() << ", right " << r.velocity.transpose();
    EXPECT_LT((l.acceleration - r.acceleration).norm(), 1e-4)
        << "acceleration at knot " << i << ": left " << l.acceleration.transpose() << ", right "
        << r.acceleration.transpose();
    EXPECT_LT(std::abs(kestrel::wrapAngle(l.yaw - r.yaw)), 1e-6) << "yaw at knot " << i;
    EXPECT_LT(std::abs(l.yaw_rate - r.yaw_rate), 1e-5) << "yaw rate at knot " << i;
  }
  // Across +-pi the short way: between 2.3 s and 4.0 s the yaw stays near pi.
  for (double t = 2.3; t <= 4.0; t += 0.01)
    EXPECT_GT(std::abs(h.at(t).yaw), 2.5) << "yaw went the long way round at t = " << t << ": " << h.at(t).yaw;
}

TEST(HermiteTrajectory, DerivativesAgreeWithCentralDifferences) {
  const HermiteTrajectory h(route());
  const double d = 1e-5;
  for (double t = 0.01; t < h.duration() - 0.01; t += 0.037) {
    const kestrel::FlatReference a = h.at(t - d), b = h.at(t + d), m = h.at(t);
    EXPECT_LT(((b.position - a.position) / (2 * d) - m.velocity).norm(), 1e-5 * (1 + m.velocity.norm())) << "t = " << t;
    EXPECT_LT(((b.velocity - a.velocity) / (2 * d) - m.acceleration).norm(), 1e-5 * (1 + m.acceleration.norm()))
        << "t = " << t;
    EXPECT_LT(((b.acceleration - a.acceleration) / (2 * d) - m.jerk).norm(), 1e-4 * (1 + m.jerk.norm())) << "t = " << t;
  }
}

TEST(HermiteTrajectory, HoldsTheLastPointAtRestAfterItsEnd) {
  const std::vector<TimedPoint> p = route();
  const HermiteTrajectory h(p);
  const kestrel::FlatReference r = h.at(h.duration() + 3.0);
  EXPECT_LT((r.position - p.back().position).norm(), 1e-12);
  EXPECT_EQ(r.velocity.norm(), 0.0);
  EXPECT_EQ(r.acceleration.norm(), 0.0);
  EXPECT_EQ(r.position, h.at(h.duration()).position) << "the end point is the same double after the end";
}

TEST(HermiteTrajectory, RefusesBadInputNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<TimedPoint> p = route();
  p[2].position.y() = nan;
  EXPECT_TRUE(contains(errorsOf(p), "points[2].position")) << errorsOf(p);
  p = route();
  p[1].velocity.z() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(contains(errorsOf(p), "points[1].velocity")) << errorsOf(p);
  p = route();
  p[3].acceleration.x() = nan;
  EXPECT_TRUE(contains(errorsOf(p), "points[3].acceleration")) << errorsOf(p);
  p = route();
  p[1].yaw = nan;
  EXPECT_TRUE(contains(errorsOf(p), "points[1].yaw")) << errorsOf(p);
  p = route();
  p[2].time = p[1].time;  // equal: not strictly increasing
  EXPECT_TRUE(contains(errorsOf(p), "points[2].time_from_start: must be strictly increasing")) << errorsOf(p);
  p = route();
  p[3].time = 2.0;  // before point 2
  EXPECT_TRUE(contains(errorsOf(p), "points[3].time_from_start")) << errorsOf(p);
  p = route();
  p[0].time = 0.5;
  EXPECT_TRUE(contains(errorsOf(p), "points[0].time_from_start: the first point must be at 0 s")) << errorsOf(p);
  p = route();
  p.back().velocity.x() = 0.3;
  EXPECT_TRUE(contains(errorsOf(p), "must be at rest")) << errorsOf(p);
  EXPECT_TRUE(contains(errorsOf({point(0.0, {0, 0, 1})}), "needs at least 2 points")) << errorsOf({point(0.0, {0, 0, 1})});
  p = route();
  p.back().time = HermiteTrajectory::kMaxDuration + 1.0;
  EXPECT_TRUE(contains(errorsOf(p), "points[4].time_from_start: at most")) << errorsOf(p);
  std::vector<TimedPoint> many(HermiteTrajectory::kMaxPoints + 1);
  for (size_t i = 0; i < many.size(); ++i) many[i].time = static_cast<double>(i);
  EXPECT_TRUE(contains(errorsOf(many), "points: at most 1000 points")) << errorsOf(many);
  EXPECT_TRUE(errorsOf(route()).empty()) << errorsOf(route());
  p = route();
  p[2].time = p[1].time;
  EXPECT_THROW(HermiteTrajectory{p}, std::invalid_argument) << "never built from a refused list";
}

TEST(PlanThrough, StartsFromTheGivenStartWhenTheFirstPointIsLater) {
  TimedPoint start = point(0.0, {0.3, -0.2, 1.0});
  start.yaw = 0.7;
  kestrel::ParamCheck c;
  // The caller's indices in the errors: its point 0 is the trajectory's knot 1.
  std::vector<TimedPoint> p = {point(2.0, {1, 0, 1}, {0.5, 0, 0}), point(2.0, {2, 0, 1})};
  EXPECT_EQ(kestrel::planThrough(start, p, c), nullptr);
  EXPECT_TRUE(contains(c.summary(), "points[1].time_from_start: must be strictly increasing")) << c.summary();
  c = kestrel::ParamCheck();
  p[1].time = 4.0;
  const auto h = kestrel::planThrough(start, p, c);
  ASSERT_NE(h, nullptr) << c.summary();
  EXPECT_EQ(h->segments(), 2u);
  EXPECT_LT((h->at(0.0).position - start.position).norm(), 1e-12);
  EXPECT_NEAR(h->at(0.0).yaw, 0.7, 1e-12);
  EXPECT_LT(h->at(0.0).velocity.norm(), 1e-12) << "from the start at rest";
  EXPECT_LT((h->at(2.0).position - p[0].position).norm(), 1e-9);
  EXPECT_LT((h->at(2.0).velocity - p[0].velocity).norm(), 1e-9);
  EXPECT_LT((h->at(4.0).position - p[1].position).norm(), 1e-9);
  // A first point at 0 s is the start itself: no point is put in front.
  c = kestrel::ParamCheck();
  const auto g = kestrel::planThrough(start, route(), c);
  ASSERT_NE(g, nullptr) << c.summary();
  EXPECT_EQ(g->segments(), 4u);
  // One point later than 0 s: from the start to it. One at 0 s is a go-to, not a trajectory.
  c = kestrel::ParamCheck();
  const auto one = kestrel::planThrough(start, {point(3.0, {1, 1, 1.5})}, c);
  ASSERT_NE(one, nullptr) << c.summary();
  EXPECT_LT((one->at(3.0).position - Vector3d(1, 1, 1.5)).norm(), 1e-9);
  c = kestrel::ParamCheck();
  EXPECT_EQ(kestrel::planThrough(start, {point(0.0, {1, 1, 1.5})}, c), nullptr);
  EXPECT_TRUE(contains(c.summary(), "points[0].time_from_start")) << c.summary();
  c = kestrel::ParamCheck();
  EXPECT_EQ(kestrel::planThrough(start, {}, c), nullptr);
  EXPECT_TRUE(contains(c.summary(), "points: needs at least one point")) << c.summary();
}

}  // namespace
