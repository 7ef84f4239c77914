// The supervisor's side of the standard ROS inputs (docs/architecture.md,
// "ROS interface"): takeoff to a height in a duration, the velocity mode
// (cmd_vel: limits, the fence, the body frame, the timeout back to hold), the
// go-to at the goal's height (rviz's 2D Nav Goal) and where a new plan
// starts. Updates at dt = 1/64 s (exact times), with a fake vehicle that
// jumps to the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "kestrel/supervisor/flight_supervisor.hpp"
#include "kestrel/trajectory/polynomial_trajectories.hpp"
#include "kestrel_config/config.hpp"
#include "supervisor_rig.hpp"

namespace {

using Eigen::Vector3d;
using kestrel::FlightState;
using kestrel::FlightSupervisor;

const double kNan = std::numeric_limits<double>::quiet_NaN();
using supervisor_rig::contains;
using supervisor_rig::kDt;
using supervisor_rig::Rig;
using supervisor_rig::shippedSupervisor;

TEST(TakeoffTo, ClimbsToTheHeightInTheDuration) {
  Rig rig;
  rig.tick();
  const auto r = rig.sup.takeoffTo(2.0, 5.0);
  ASSERT_TRUE(r.accepted) << r.message.c_str();
  EXPECT_TRUE(contains(r.message.c_str(), "in 5 s")) << r.message.c_str();
  const double t0 = rig.t;
  double reached = -1.0, fastest = 0.0;
  for (int i = 0; i < 64 * 20 && rig.sup.state() != FlightState::kFlying; ++i) {
    rig.tick();
    fastest = std::max(fastest, rig.ref.velocity.z());
    if (reached < 0.0 && rig.ref.position.z() >= 2.0 - 1e-9) reached = rig.t - t0;
  }
  ASSERT_EQ(rig.sup.state(), FlightState::kFlying);
  EXPECT_NEAR(rig.x.position.z(), 2.0, 1e-9);
  // The trapezoid at climb_accel 1 m/s^2 lasting 5 s over 2 m cruises at
  // (5 - sqrt(25 - 8)) / 2 = 0.438 m/s; the discrete braking ends within a few ticks of 5 s.
  EXPECT_NEAR(reached, 5.0, 4 * kDt) << "the climb reference reached 2 m after " << reached << " s";
  EXPECT_NEAR(fastest, 0.5 * (5.0 - std::sqrt(17.0)), 1e-3) << "cruise speed [m/s]";
}

TEST(TakeoffTo, RefusesBadHeightsAndDurationsNamingTheLimit) {
  Rig rig;
  rig.tick();
  struct Case {
    double height, duration;
    const char* says;
  } cases[] = {
      {0.0, 3.0, "height must be a finite number > 0"},
      {-1.0, 3.0, "height must be a finite number > 0"},
      {kNan, 3.0, "height must be a finite number > 0"},
      {9.0, 10.0, "outside the geofence"},
      {0.1, 3.0, "supervisor.min_flight_height"},
      {1.0, -1.0, "duration must be in [0, 600]"},
      {1.0, kNan, "duration must be in [0, 600]"},
      {1.0, 601.0, "duration must be in [0, 600]"},
      {2.0, 1.0, "supervisor.climb_accel"},  // 2 m at 1 m/s^2 needs >= 2.83 s
  };
  for (const Case& c : cases) {
    const auto r = rig.sup.takeoffTo(c.height, c.duration);
    EXPECT_FALSE(r.accepted) << c.height << " m in " << c.duration << " s";
    EXPECT_TRUE(contains(r.message.c_str(), c.says)) << "expected '" << c.says << "', got: " << r.message.c_str();
  }
  rig.tick();
  EXPECT_EQ(rig.sup.state(), FlightState::kLanded) << "refusals change nothing";
  ASSERT_TRUE(rig.sup.takeoffTo(1.5, 0.0).accepted) << "duration 0: at climb_rate";
  EXPECT_EQ(rig.sup.goal().z(), 1.5);
}

TEST(VelocityMode, FliesTheCommandedVelocityThenHoldsAfterTheTimeout) {
  Rig rig;
  rig.fly();
  const Vector3d start = rig.x.position;
  for (int i = 0; i < 3 * 64; ++i) {  // 3 s of commands at every update
    ASSERT_TRUE(rig.sup.velocity(Vector3d(0.5, -0.25, 0.1), 0.2).accepted);
    rig.tick();
  }
  EXPECT_TRUE(rig.sup.velocityMode());
  EXPECT_LT((rig.ref.velocity - Vector3d(0.5, -0.25, 0.1)).norm(), 1e-9)
      << "reference velocity " << rig.ref.velocity.transpose();
  EXPECT_NEAR(rig.ref.yaw_rate, 0.2, 1e-12);
  // Ramped at cmd_vel_accel 2 m/s^2: 0.57 m/s reached in 0.29 s; x moved 0.5 * (3 - 0.14) m.
  EXPECT_NEAR(rig.x.position.x() - start.x(), 0.5 * 3.0, 0.1);
  EXPECT_EQ(rig.sup.goal(), rig.ref.position) << "the goal moves with the reference";
  // Commands stop: cmd_vel_timeout (0.5 s) later it holds where it is.
  int ticks = 0;
  while (rig.sup.velocityMode() && ticks < 64) {
    rig.tick();
    ++ticks;
  }
  EXPECT_FALSE(rig.sup.velocityMode());
  EXPECT_NEAR(ticks * kDt, rig.params.cmd_vel_timeout, 2 * kDt) << "held after " << ticks * kDt << " s";
  const Vector3d held = rig.sup.goal();
  for (int i = 0; i < 64; ++i) rig.tick();
  EXPECT_EQ(rig.sup.goal(), held);
  EXPECT_EQ(rig.ref.velocity.norm(), 0.0);
}

TEST(VelocityMode, LimitedToMaxSpeedAndStopsInsideTheFence) {
  // At the shipped 2 m/s^2 the 4.9 m to the fence allow only sqrt(2 * 4.9)
  // = 3.1 m/s (accelerate, then brake): at 20 m/s^2 max_speed is what binds.
  kestrel::SupervisorParams p = shippedSupervisor();
  p.cmd_vel_accel = 20.0;
  Rig rig(p);
  rig.fly();
  auto r = rig.sup.velocity(Vector3d(20.0, 0.0, 0.0), 50.0);
  ASSERT_TRUE(r.accepted);
  EXPECT_TRUE(contains(r.message.c_str(), "supervisor.max_speed")) << r.message.c_str();
  double fastest = 0.0, furthest = -1e9;
  for (int i = 0; i < 10 * 64; ++i) {
    rig.sup.velocity(Vector3d(20.0, 0.0, 0.0), 0.0);
    rig.tick();
    fastest = std::max(fastest, rig.ref.velocity.norm());
    furthest = std::max(furthest, rig.ref.position.x());
  }
  EXPECT_LE(fastest, rig.params.max_speed + 1e-9);
  EXPECT_GT(fastest, 0.9 * rig.params.max_speed) << "it does go fast";
  EXPECT_LE(furthest, rig.params.fence_max.x() - 0.1 + 1e-9) << "expected at most 0.1 m inside the fence";
  EXPECT_NEAR(rig.ref.position.x(), rig.params.fence_max.x() - 0.1, 0.01) << "stopped at the margin";
  EXPECT_LT(rig.ref.velocity.norm(), 0.05);
  // Down: not below the minimum flight height.
  for (int i = 0; i < 10 * 64; ++i) {
    rig.sup.velocity(Vector3d(0.0, 0.0, -1.0), 0.0);
    rig.tick();
  }
  EXPECT_GE(rig.ref.position.z(), rig.params.ground_height + rig.params.min_flight_height - 1e-9);
}

TEST(VelocityMode, BodyFrameTurnsWithTheHeading) {
  kestrel::SupervisorParams p = shippedSupervisor();
  p.cmd_vel_frame = kestrel::VelocityFrame::kBody;
  Rig rig(p);
  rig.fly();
  ASSERT_TRUE(rig.sup.goTo(rig.x.position, M_PI / 2).accepted);  // face +y
  for (int i = 0; i < 64; ++i) rig.tick();
  const Vector3d start = rig.x.position;
  for (int i = 0; i < 2 * 64; ++i) {
    rig.sup.velocity(Vector3d(0.5, 0.0, 0.0), 0.0);  // forward
    rig.tick();
  }
  const Vector3d moved = rig.x.position - start;
  EXPECT_GT(moved.y(), 0.8) << "forward is +y when facing +y; moved " << moved.transpose();
  EXPECT_LT(std::abs(moved.x()), 1e-6) << moved.transpose();
}

TEST(VelocityMode, RefusedWhenNotFiniteOrNotFlying) {
  Rig rig;
  rig.tick();
  auto r = rig.sup.velocity(Vector3d(0.1, 0, 0), 0.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message.c_str(), "needs flying")) << r.message.c_str();
  rig.fly();
  const Vector3d goal = rig.sup.goal();
  r = rig.sup.velocity(Vector3d(kNan, 0, 0), 0.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message.c_str(), "linear")) << r.message.c_str();
  r = rig.sup.velocity(Vector3d::Zero(), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message.c_str(), "angular.z")) << r.message.c_str();
  rig.tick();
  EXPECT_FALSE(rig.sup.velocityMode());
  EXPECT_EQ(rig.sup.goal(), goal) << "refusals change nothing";
}

TEST(VelocityMode, AGoToOrHoldEndsIt) {
  Rig rig;
  rig.fly();
  rig.sup.velocity(Vector3d(0.3, 0, 0), 0.0);
  rig.tick();
  ASSERT_TRUE(rig.sup.velocityMode());
  ASSERT_TRUE(rig.sup.goTo(Vector3d(0, 0, 1.5), 0.0).accepted);
  EXPECT_FALSE(rig.sup.velocityMode());
  rig.tick();
  EXPECT_EQ(rig.sup.goal(), Vector3d(0, 0, 1.5));
  rig.sup.velocity(Vector3d(0.3, 0, 0), 0.0);
  rig.tick();
  ASSERT_TRUE(rig.sup.hold().accepted);
  EXPECT_FALSE(rig.sup.velocityMode());
}

TEST(GoToAtGoalHeight, KeepsTheGoalsHeight) {
  Rig rig;
  rig.fly();
  ASSERT_TRUE(rig.sup.goTo(Vector3d(0, 0, 1.7), 0.0).accepted);
  const auto r = rig.sup.goToAtGoalHeight(1.0, -2.0, 1.2);
  ASSERT_TRUE(r.accepted) << r.message.c_str();
  EXPECT_EQ(rig.sup.goal(), Vector3d(1.0, -2.0, 1.7));
  EXPECT_NEAR(rig.sup.goalYaw(), 1.2, 1e-12);
  EXPECT_FALSE(rig.sup.goToAtGoalHeight(50.0, 0.0, 0.0).accepted) << "outside the fence";
  EXPECT_EQ(rig.sup.goal(), Vector3d(1.0, -2.0, 1.7));
  EXPECT_FALSE(rig.sup.goToAtGoalHeight(0.0, 0.0, kNan).accepted);
}

TEST(PlanStart, TheGoalAtRestOrTheReferenceInProgress) {
  Rig rig;
  rig.fly();
  kestrel::TimedPoint s = rig.sup.planStart();
  EXPECT_EQ(s.position, rig.sup.goal());
  EXPECT_EQ(s.velocity.norm(), 0.0);
  kestrel::TrajectoryEnd a, b;
  a.position = rig.sup.goal();
  b.position = a.position + Vector3d(2.0, 0.0, 0.0);
  ASSERT_TRUE(rig.sup.followTrajectory(std::make_shared<kestrel::QuinticTrajectory>(a, b, 4.0)).accepted);
  for (int i = 0; i < 2 * 64; ++i) rig.tick();
  s = rig.sup.planStart();
  EXPECT_EQ(s.position, rig.ref.position) << "mid-trajectory: the reference";
  EXPECT_GT(s.velocity.x(), 0.5);
  // A new trajectory from there is accepted (it starts at the reference, not at the old goal).
  kestrel::TrajectoryEnd c;
  c.position = s.position;
  c.velocity = s.velocity;
  c.acceleration = s.acceleration;
  kestrel::TrajectoryEnd d;
  d.position = s.position + Vector3d(0.0, 1.0, 0.0);
  const auto r = rig.sup.followTrajectory(std::make_shared<kestrel::QuinticTrajectory>(c, d, 3.0));
  EXPECT_TRUE(r.accepted) << r.message.c_str();
}

// A fleet (docs/swarm.md): no go-to, takeoff or trajectory end closer than
// supervisor.min_target_separation to another vehicle's target; the
// refusal names the vehicle, the distance and the limit, and keeps the goal.
TEST(TargetSeparation, RefusedCloserThanTheSeparationToAnotherVehicle) {
  Rig rig;
  ASSERT_GT(rig.params.min_target_separation, 0.0) << "the shipped vehicle keeps targets apart";
  const double sep = rig.params.min_target_separation;
  rig.fly();
  const Vector3d start_goal = rig.sup.goal();
  rig.sup.setOtherTargets({{"b", Vector3d(1.0, 0.0, 1.0)}, {"c", Vector3d(-1.0, 0.0, 1.0)}});
  auto r = rig.sup.goTo(Vector3d(1.0, 0.0, 1.0 + 0.9 * sep), 0.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message.c_str(), "vehicle 'b'") && contains(r.message.c_str(), "min_target_separation"))
      << r.message.c_str();
  EXPECT_EQ(rig.sup.goal(), start_goal) << "a refused go-to keeps the goal";
  r = rig.sup.goToAtGoalHeight(-1.0 + 0.5 * sep, 0.0, 0.0);
  EXPECT_FALSE(r.accepted) << "the 2D Nav Goal too: " << r.message.c_str();
  EXPECT_TRUE(contains(r.message.c_str(), "vehicle 'c'")) << r.message.c_str();
  r = rig.sup.goTo(Vector3d(1.0, 0.0, 1.0 + 1.1 * sep), 0.0);
  EXPECT_TRUE(r.accepted) << "just past the separation: " << r.message.c_str();
  // A trajectory is judged by its end.
  kestrel::TrajectoryEnd a, b;
  a.position = rig.sup.goal();
  b.position = Vector3d(-1.0, 0.2 * sep, 1.0);
  r = rig.sup.followTrajectory(std::make_shared<kestrel::QuinticTrajectory>(a, b, 4.0));
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message.c_str(), "trajectory refused") && contains(r.message.c_str(), "vehicle 'c'"))
      << r.message.c_str();
  EXPECT_FALSE(rig.sup.followingTrajectory());
  // Without other vehicles (or with the check off) the same targets are accepted.
  rig.sup.setOtherTargets({});
  EXPECT_TRUE(rig.sup.goTo(Vector3d(1.0, 0.0, 1.0), 0.0).accepted);
  kestrel::SupervisorParams off = shippedSupervisor();
  off.min_target_separation = 0.0;
  Rig unchecked(off);
  unchecked.fly();
  unchecked.sup.setOtherTargets({{"b", Vector3d(0.0, 0.0, 1.0)}});
  EXPECT_TRUE(unchecked.sup.goTo(Vector3d(0.0, 0.0, 1.0), 0.0).accepted) << "min_target_separation 0: no check";
}

TEST(TargetSeparation, TakeoffAboveAnotherVehiclesTargetIsRefused) {
  Rig rig;
  rig.bringTo(FlightState::kArmed);
  rig.sup.setOtherTargets({{"b", Vector3d(rig.x.position.x(), rig.x.position.y(), 1.0)}});
  const auto r = rig.sup.takeoffTo(1.0, 0.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message.c_str(), "takeoff refused") && contains(r.message.c_str(), "vehicle 'b'"))
      << r.message.c_str();
  EXPECT_EQ(rig.sup.state(), FlightState::kArmed);
}

}  // namespace
