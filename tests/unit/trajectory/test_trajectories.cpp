// Trajectories: the quintic's boundary conditions ([me425_hw2] eq. 8), the
// minimum-snap curve through waypoints (at rest at the ends, continuous to
// the snap and beyond at the waypoints, and of least snap), the helix, circle
// and figure-eight with their smooth start; every derivative checked against
// central differences of the one below it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kestrel/trajectory/periodic_trajectories.hpp"
#include "kestrel/trajectory/polynomial_trajectories.hpp"

namespace {

using Eigen::Vector3d;

// Each derivative against the central difference of the one below.
void expectConsistentDerivatives(const kestrel::Trajectory& tr, double tol, const char* what) {
  const double h = 1e-5;
  for (double t = 0.01; t < tr.duration() - 0.01; t += tr.duration() / 97.0) {
    const kestrel::FlatReference a = tr.at(t - h), b = tr.at(t + h), m = tr.at(t);
    auto check = [&](const Vector3d& lo, const Vector3d& hi, const Vector3d& d, const char* name) {
      const Vector3d fd = (hi - lo) / (2.0 * h);
      EXPECT_LT((fd - d).norm(), tol * (1.0 + d.norm())) << what << ": " << name << " at t = " << t << ": expected "
                                                          << fd.transpose() << ", got " << d.transpose();
    };
    check(a.position, b.position, m.velocity, "velocity");
    check(a.velocity, b.velocity, m.acceleration, "acceleration");
    check(a.acceleration, b.acceleration, m.jerk, "jerk");
    check(a.jerk, b.jerk, m.snap, "snap");
    EXPECT_NEAR((b.yaw - a.yaw) / (2 * h), m.yaw_rate, tol * (1.0 + std::abs(m.yaw_rate))) << what << " yaw rate";
  }
}

TEST(QuinticTrajectory, MeetsPositionVelocityAccelerationAtBothEnds) {
  kestrel::TrajectoryEnd s, e;
  s.position = {0.0, 1.0, 1.0};
  s.velocity = {0.5, 0.0, -0.2};
  s.acceleration = {0.0, 0.3, 0.0};
  s.yaw = 0.2;
  e.position = {2.0, -1.0, 1.5};
  e.velocity = {0.0, 0.1, 0.0};
  e.acceleration = {-0.2, 0.0, 0.1};
  e.yaw = -0.4;
  const kestrel::QuinticTrajectory q(s, e, 3.0);
  const kestrel::FlatReference a = q.at(0.0), b = q.at(3.0);
  EXPECT_LT((a.position - s.position).norm(), 1e-12);
  EXPECT_LT((a.velocity - s.velocity).norm(), 1e-12);
  EXPECT_LT((a.acceleration - s.acceleration).norm(), 1e-12);
  EXPECT_LT((b.position - e.position).norm(), 1e-12);
  EXPECT_LT((b.velocity - e.velocity).norm(), 1e-12);
  EXPECT_LT((b.acceleration - e.acceleration).norm(), 1e-12);
  EXPECT_NEAR(a.yaw, 0.2, 1e-12);
  EXPECT_NEAR(b.yaw, -0.4, 1e-12);
  expectConsistentDerivatives(q, 1e-5, "quintic");
  // [me425_hw2] eq. 8 for 0 -> 1 over 1 s at rest: 10 t^3 - 15 t^4 + 6 t^5.
  const Eigen::VectorXd c = kestrel::QuinticTrajectory::coefficients(0, 0, 0, 1, 0, 0, 1.0);
  const double expected[6] = {0, 0, 0, 10, -15, 6};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(c[i], expected[i], 1e-12) << "a" << i;
}

TEST(QuinticTrajectory, SmoothGoToRespectsSpeedAndAccelerationLimits) {
  const kestrel::QuinticTrajectory q = kestrel::smoothGoTo(Vector3d(0, 0, 1), 0.0, Vector3d(3, 4, 1), 1.0, 1.0, 2.0);
  double vmax = 0.0, amax = 0.0;
  for (double t = 0.0; t <= q.duration(); t += 1e-3) {
    vmax = std::max(vmax, q.at(t).velocity.norm());
    amax = std::max(amax, q.at(t).acceleration.norm());
  }
  EXPECT_LE(vmax, 1.0 + 1e-9);
  EXPECT_NEAR(vmax, 1.0, 1e-3) << "5 m at 1 m/s: the speed limit decides the duration (9.375 s)";
  EXPECT_LE(amax, 2.0 + 1e-9);
  EXPECT_LT((q.at(q.duration() + 5.0).position - Vector3d(3, 4, 1)).norm(), 1e-12) << "holds the end";
  EXPECT_EQ(q.at(q.duration() + 5.0).velocity.norm(), 0.0);
}

std::vector<kestrel::Waypoint> squareWaypoints() {
  std::vector<kestrel::Waypoint> w(5);
  w[0].position = {0, 0, 1};
  w[1].position = {1, 0, 1.2};
  w[1].yaw = 0.5;
  w[2].position = {1, 1, 1.0};
  w[3].position = {0, 1, 1.3};
  w[3].yaw = -0.5;
  w[4].position = {0, 0, 1};
  return w;
}

TEST(MinimumSnapTrajectory, ThroughTheWaypointsAtRestAtTheEndsContinuousToSnap) {
  const std::vector<kestrel::Waypoint> w = squareWaypoints();
  const std::vector<double> times = {2.0, 1.5, 2.5, 2.0};
  const kestrel::MinimumSnapTrajectory m(w, times);
  double t = 0.0;
  for (size_t i = 0; i < w.size(); ++i) {
    EXPECT_LT((m.at(t).position - w[i].position).norm(), 1e-9) << "waypoint " << i;
    EXPECT_NEAR(m.at(t).yaw, w[i].yaw, 1e-9) << "waypoint " << i;
    if (i < times.size()) t += times[i];
  }
  for (const double end : {0.0, m.duration()}) {
    EXPECT_LT(m.at(end).velocity.norm(), 1e-9) << "at rest at t = " << end;
    EXPECT_LT(m.at(end).acceleration.norm(), 1e-9);
    EXPECT_LT(m.at(end).jerk.norm(), 1e-9);
  }
  // Continuity at the interior waypoints, from both sides.
  t = 0.0;
  for (size_t i = 0; i + 1 < times.size(); ++i) {
    t += times[i];
    const kestrel::FlatReference l = m.at(t - 1e-7), r = m.at(t + 1e-7);
    EXPECT_LT((l.velocity - r.velocity).norm(), 1e-5) << "velocity at waypoint " << i + 1;
    EXPECT_LT((l.acceleration - r.acceleration).norm(), 1e-5) << "acceleration";
    EXPECT_LT((l.jerk - r.jerk).norm(), 1e-4) << "jerk";
    EXPECT_LT((l.snap - r.snap).norm(), 1e-3) << "snap at waypoint " << i + 1;
  }
  expectConsistentDerivatives(m, 1e-4, "minimum snap");
}

TEST(MinimumSnapTrajectory, AnyAdmissibleChangeCostsMoreSnap) {
  // Adding a bump that keeps the waypoints and the rest conditions, e.g.
  // e u^4 (T - u)^4 on one axis of one segment, can only raise the integral
  // of the squared snap (the solution is the minimiser).
  const std::vector<kestrel::Waypoint> w = squareWaypoints();
  const std::vector<double> times = {2.0, 1.5, 2.5, 2.0};
  const kestrel::MinimumSnapTrajectory m(w, times);
  const double base = m.snapCost();
  // Numerical cost of the snap plus the bump's snap on segment 1, x axis.
  const double T = times[1], t0 = times[0];
  for (const double eps : {1e-2, -1e-2, 1e-3}) {
    double cost = 0.0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const double t = m.duration() * (k + 0.5) / n;
      Vector3d snap = m.at(t).snap;
      const double u = t - t0;
      if (u > 0.0 && u < T) {
        // d^4/du^4 of u^4 (T - u)^4 = 24 (T^4 - 20 T^3 u + 90 T^2 u^2 - 140 T u^3 + 70 u^4)
        snap.x() += eps * 24.0 * (std::pow(T, 4) - 20 * std::pow(T, 3) * u + 90 * T * T * u * u - 140 * T * std::pow(u, 3) +
                                  70 * std::pow(u, 4));
      }
      cost += snap.squaredNorm() * m.duration() / n;
    }
    EXPECT_GT(cost, base * (1.0 + 1e-9)) << "bump " << eps;
  }
}

TEST(MinimumSnapTrajectory, BadWaypointsAreRefusedNamingTheField) {
  std::vector<kestrel::Waypoint> w = squareWaypoints();
  kestrel::ParamCheck c;
  kestrel::MinimumSnapTrajectory::validate(w, {1.0, 1.0}, c);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.summary().find("segment_times"), std::string::npos) << c.summary();
  w[2].position.x() = std::nan("");
  kestrel::ParamCheck d;
  kestrel::MinimumSnapTrajectory::validate(w, {1.0, 1.0, 1.0, 1.0}, d);
  EXPECT_NE(d.summary().find("waypoints[2].position"), std::string::npos) << d.summary();
  EXPECT_THROW(kestrel::MinimumSnapTrajectory(w, {1.0, 1.0, 1.0, 1.0}), std::invalid_argument);
}

// The solve is O(segments^3): a 250-segment request held the position
// controller's service thread for 6 s. Bounded, and refused naming the limit.
TEST(MinimumSnapTrajectory, ARequestOfMoreThanTheMaximumSegmentsIsRefusedNamingTheLimit) {
  const size_t most = kestrel::MinimumSnapTrajectory::kMaxSegments;
  std::vector<kestrel::Waypoint> w(most + 1);
  for (size_t i = 0; i < w.size(); ++i) w[i].position = Eigen::Vector3d(0.1 * static_cast<double>(i), 0.0, 1.0);
  kestrel::ParamCheck ok;
  kestrel::MinimumSnapTrajectory::validate(w, std::vector<double>(most, 0.5), ok);
  EXPECT_TRUE(ok.ok()) << "the maximum itself is flown: " << ok.summary();
  w.emplace_back();
  kestrel::ParamCheck c;
  kestrel::MinimumSnapTrajectory::validate(w, std::vector<double>(most + 1, 0.5), c);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.summary().find("at most " + std::to_string(most + 1) + " waypoints"), std::string::npos) << c.summary();
  std::vector<kestrel::Waypoint> huge(1000000);
  kestrel::ParamCheck h;
  kestrel::MinimumSnapTrajectory::validate(huge, std::vector<double>(999999, std::nan("")), h);
  EXPECT_LT(h.summary().size(), 200u) << "one refusal, not a million";
}

TEST(HelixTrajectory, Mishra2017HelixStartsAtRestAndRunsAtItsSpeed) {
  kestrel::HelixParams p;  // radius 1 m, 0.5 rad/s, climb 0.1 m/s, 50 s, 2 s ramp
  const kestrel::HelixTrajectory h(p);
  const kestrel::FlatReference s = h.at(0.0);
  EXPECT_LT((s.position - Vector3d(1.0, 0.0, 1.0)).norm(), 1e-12) << "starts on the helix";
  EXPECT_LT(s.velocity.norm() + s.acceleration.norm() + s.jerk.norm(), 1e-12) << "from rest";
  const kestrel::FlatReference c = h.at(10.0);
  EXPECT_NEAR(c.velocity.norm(), std::sqrt(0.5 * 0.5 + 0.1 * 0.1), 1e-12) << "r w tangential, 0.1 m/s up";
  EXPECT_NEAR(c.acceleration.norm(), 1.0 * 0.25, 1e-12) << "centripetal r w^2";
  EXPECT_NEAR(std::hypot(c.position.x(), c.position.y()), 1.0, 1e-12);
  EXPECT_NEAR(c.position.z(), 1.0 + 0.1 * (10.0 - 1.0), 1e-12) << "s = t - ramp / 2 after the ramp";
  // Continuous through the end of the ramp.
  const kestrel::FlatReference a = h.at(2.0 - 1e-7), b = h.at(2.0 + 1e-7);
  EXPECT_LT((a.snap - b.snap).norm(), 1e-4);
  expectConsistentDerivatives(h, 1e-4, "helix");
  kestrel::HelixParams circle = p;
  circle.climb_rate = 0.0;
  EXPECT_STREQ(kestrel::HelixTrajectory(circle).name(), "circle");
}

TEST(FigureEightTrajectory, CrossesTheCentreAndDerivativesAgree) {
  kestrel::FigureEightParams p;
  const kestrel::FigureEightTrajectory f(p);
  EXPECT_LT((f.at(0.0).position - p.center).norm(), 1e-12);
  double xmax = 0.0, ymax = 0.0;
  for (double t = 0.0; t < p.duration; t += 0.01) {
    xmax = std::max(xmax, std::abs(f.at(t).position.x()));
    ymax = std::max(ymax, std::abs(f.at(t).position.y()));
  }
  EXPECT_NEAR(xmax, 1.0, 1e-3);
  EXPECT_NEAR(ymax, 0.5, 1e-3);
  expectConsistentDerivatives(f, 1e-4, "figure eight");
}

}  // namespace
