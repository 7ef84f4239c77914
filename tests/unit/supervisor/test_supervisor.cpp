// FlightSupervisor state machine (the table at the top of
// flight_supervisor.hpp), MissionSequencer, DelayLine and the step metrics.
//
// Updates run at dt = 1/64 s so that times and accumulated durations are
// exact in binary floating point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "kestrel/common/delay_line.hpp"
#include "kestrel/supervisor/flight_supervisor.hpp"
#include "kestrel/trajectory/periodic_trajectories.hpp"
#include "kestrel/supervisor/mission.hpp"
#include "kestrel/eval/step_metrics.hpp"
#include "kestrel_config/config.hpp"
#include "supervisor_rig.hpp"

namespace {

using Eigen::Vector3d;
using kestrel::CommandResult;
using kestrel::FlightState;
using kestrel::FlightSupervisor;
using kestrel::MissionParams;
using kestrel::MissionSequencer;
using kestrel::MissionStatus;
using kestrel::MissionStep;

using supervisor_rig::contains;
using supervisor_rig::kDt;
using supervisor_rig::Rig;
using supervisor_rig::shippedSupervisor;

const FlightState kAllStates[] = {FlightState::kLanded, FlightState::kTakingOff, FlightState::kFlying,
                                  FlightState::kLanding, FlightState::kEmergency, FlightState::kArmed};

enum class Command { kTakeoff, kLand, kLandNow, kGoTo, kEstop, kArm, kDisarm, kHold };
const char* name(Command c) {
  switch (c) {
    case Command::kTakeoff: return "takeoff";
    case Command::kLand: return "land";
    case Command::kLandNow: return "land_now";
    case Command::kGoTo: return "goto";
    case Command::kEstop: return "estop";
    case Command::kArm: return "arm";
    case Command::kDisarm: return "disarm";
    case Command::kHold: return "hold";
  }
  return "?";
}

struct Expectation {
  bool accepted;
  FlightState next;  // state after the following update
};

// The table of flight_supervisor.hpp (emergency entered at rest on the ground).
Expectation expected(FlightState s, Command c) {
  switch (c) {
    case Command::kTakeoff:
      if (s == FlightState::kLanded || s == FlightState::kEmergency || s == FlightState::kArmed)
        return {true, FlightState::kTakingOff};
      return {false, s};
    case Command::kArm:
      if (s == FlightState::kLanded) return {true, FlightState::kArmed};
      return {false, s};
    case Command::kDisarm:
      if (s == FlightState::kArmed) return {true, FlightState::kLanded};
      return {false, s};
    case Command::kHold:
      if (s == FlightState::kFlying) return {true, FlightState::kFlying};
      return {false, s};
    case Command::kLand:
      if (s == FlightState::kFlying || s == FlightState::kTakingOff) return {true, FlightState::kLanding};
      return {false, s};
    case Command::kLandNow:
      if (s == FlightState::kFlying || s == FlightState::kTakingOff || s == FlightState::kLanding)
        return {true, FlightState::kLanding};
      return {false, s};
    case Command::kGoTo:
      if (s == FlightState::kFlying) return {true, FlightState::kFlying};
      return {false, s};
    case Command::kEstop:
      return {true, FlightState::kEmergency};
  }
  return {false, s};
}

TEST(FlightSupervisor, EveryCommandInEveryState) {
  const Vector3d target(1.0, -1.0, 1.5);
  for (FlightState s : kAllStates) {
    for (Command c : {Command::kTakeoff, Command::kLand, Command::kLandNow, Command::kGoTo, Command::kEstop, Command::kArm,
                      Command::kDisarm, Command::kHold}) {
      SCOPED_TRACE(std::string(name(c)) + " in state " + kestrel::toString(s));
      Rig rig;
      rig.bringTo(s);
      ASSERT_EQ(rig.sup.state(), s);
      CommandResult r;
      switch (c) {
        case Command::kTakeoff: r = rig.sup.takeoff(0.0); break;
        case Command::kLand: r = rig.sup.land(); break;
        case Command::kLandNow: r = rig.sup.landNow(); break;
        case Command::kGoTo: r = rig.sup.goTo(target, 0.3); break;
        case Command::kEstop: r = rig.sup.emergencyStop(); break;
        case Command::kArm: r = rig.sup.arm(); break;
        case Command::kDisarm: r = rig.sup.disarm(); break;
        case Command::kHold: r = rig.sup.hold(); break;
      }
      const Expectation e = expected(s, c);
      EXPECT_EQ(r.accepted, e.accepted) << r.message;
      if (!r.accepted) {
        EXPECT_TRUE(contains(r.message, "refused")) << r.message;
        EXPECT_TRUE(contains(r.message, kestrel::toString(s))) << "names the state: " << r.message;
      }
      rig.tick(false);
      EXPECT_EQ(rig.sup.state(), e.next) << kestrel::toString(rig.sup.state());
      EXPECT_EQ(rig.sup.armed(), e.next == FlightState::kTakingOff || e.next == FlightState::kFlying ||
                                     e.next == FlightState::kLanding || e.next == FlightState::kArmed);
      if (c == Command::kGoTo && e.accepted) {
        EXPECT_EQ(rig.sup.goal(), target);
        EXPECT_EQ(rig.sup.goalYaw(), 0.3);
        EXPECT_EQ(rig.sup.reference().position, target);
      }
    }
  }
}

TEST(FlightSupervisor, TakeoffHeightAndGoal) {
  Rig rig;
  rig.x.position = {1.0, 2.0, 0.0};
  rig.tick(false);
  ASSERT_TRUE(rig.sup.takeoff(2.0).accepted);
  EXPECT_EQ(rig.sup.goal(), Vector3d(1.0, 2.0, 2.0));
  EXPECT_FALSE(rig.sup.takeoff(9.0).accepted) << "8 m fence ceiling";
  EXPECT_TRUE(contains(rig.sup.takeoff(9.0).message, "geofence"));
  EXPECT_FALSE(rig.sup.takeoff(std::numeric_limits<double>::quiet_NaN()).accepted);
  ASSERT_TRUE(rig.sup.takeoff(-1.0).accepted) << "<= 0: the configured 1 m";
  EXPECT_EQ(rig.sup.goal(), Vector3d(1.0, 2.0, 1.0));
}

TEST(FlightSupervisor, EmergencyTakeoffOnlyOnceAtRest) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  ASSERT_TRUE(rig.sup.emergencyStop().accepted);
  // Motors cut at 1 m: the vehicle is falling.
  rig.x.velocity = {0.0, 0.0, -2.0};
  rig.x.position.z() = 0.8;
  rig.tick(false);
  ASSERT_EQ(rig.sup.state(), FlightState::kEmergency);
  ASSERT_FALSE(rig.sup.armed());
  const CommandResult r = rig.sup.takeoff(0.0);
  EXPECT_FALSE(r.accepted);
  rig.tick(false);
  EXPECT_EQ(rig.sup.state(), FlightState::kEmergency);
  EXPECT_FALSE(rig.sup.armed());
}

TEST(FlightSupervisor, GotoRefusesNonFiniteTargets) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  const Vector3d goal = rig.sup.goal();
  const double yaw = rig.sup.goalYaw();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<Vector3d, double>> bad = {
      {{nan, 0.0, 1.0}, 0.0}, {{0.0, inf, 1.0}, 0.0}, {{0.0, 0.0, -inf}, 0.0}, {{1.0, 1.0, 1.0}, nan}, {{1.0, 1.0, 1.0}, inf}};
  for (const auto& [target, y] : bad) {
    const CommandResult r = rig.sup.goTo(target, y);
    EXPECT_FALSE(r.accepted) << target.transpose() << " yaw " << y;
    EXPECT_TRUE(contains(r.message, "finite")) << r.message;
    EXPECT_EQ(rig.sup.goal(), goal) << "goal unchanged";
    EXPECT_EQ(rig.sup.goalYaw(), yaw);
  }
  rig.tick();
  EXPECT_EQ(rig.sup.state(), FlightState::kFlying);
  EXPECT_EQ(rig.sup.reference().position, goal);
  EXPECT_TRUE(rig.sup.reference().position.allFinite());
}

TEST(FlightSupervisor, GotoRefusesTargetsOutsideTheFence) {
  Rig rig;  // fence [-5, 5] x [-5, 5] x [0, 8]
  rig.bringTo(FlightState::kFlying);
  const Vector3d goal = rig.sup.goal();
  for (const Vector3d& target : {Vector3d(6.0, 0.0, 1.0), Vector3d(0.0, -5.01, 1.0), Vector3d(0.0, 0.0, 8.5),
                                 Vector3d(0.0, 0.0, -0.1)}) {
    const CommandResult r = rig.sup.goTo(target, 0.0);
    EXPECT_FALSE(r.accepted) << target.transpose();
    EXPECT_TRUE(contains(r.message, "geofence")) << r.message;
    EXPECT_EQ(rig.sup.goal(), goal);
  }
  // The fence is inclusive.
  EXPECT_TRUE(rig.sup.goTo(Vector3d(5.0, -5.0, 8.0), 0.0).accepted);
  EXPECT_EQ(rig.sup.goal(), Vector3d(5.0, -5.0, 8.0));
}

TEST(FlightSupervisor, EmergencyStopFromAnyState) {
  for (FlightState s : kAllStates) {
    SCOPED_TRACE(kestrel::toString(s));
    Rig rig;
    rig.bringTo(s);
    ASSERT_EQ(rig.sup.state(), s);
    const CommandResult r = rig.sup.emergencyStop();
    EXPECT_TRUE(r.accepted);
    EXPECT_EQ(rig.sup.state(), FlightState::kEmergency) << "immediately, before the next update";
    EXPECT_FALSE(rig.sup.armed());
    rig.tick();
    EXPECT_EQ(rig.sup.state(), FlightState::kEmergency);
    EXPECT_FALSE(rig.sup.armed());
  }
}

TEST(FlightSupervisor, LandingEndsLandedAfterLandedTime) {
  Rig rig;
  ASSERT_DOUBLE_EQ(rig.params.landed_time, 0.5);  // 32 updates of 1/64 s
  rig.bringTo(FlightState::kFlying);
  ASSERT_TRUE(rig.sup.land().accepted);
  int still = 0, updates = 0;
  bool touched = false;
  while (updates < 2000) {
    const bool still_now = rig.x.position.z() - rig.params.ground_height < rig.params.landed_height &&
                           rig.x.velocity.norm() < 0.1;
    still = still_now ? still + 1 : 0;
    touched = touched || still_now;
    rig.tick();
    ++updates;
    if (still >= 32) {
      EXPECT_EQ(rig.sup.state(), FlightState::kLanded) << "after " << still << " still updates";
      break;
    }
    ASSERT_EQ(rig.sup.state(), FlightState::kLanding) << "update " << updates << ", still for " << still;
    ASSERT_TRUE(rig.sup.armed());
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(rig.sup.state(), FlightState::kLanded);
  EXPECT_FALSE(rig.sup.armed());
  // Descent from 1 m at 0.4 m/s: the reference reaches the ground after
  // 1.0 / 0.4 = 2.5 s = 160 updates (and goes on to the floor 0.1 m below), the
  // fake vehicle stops there; then 32 still updates.
  EXPECT_NEAR(updates, 160 + 32, 2);
}

// --- Mission -------------------------------------------------------------

MissionStep step(MissionStep::Action a, double timeout = 30.0) {
  MissionStep s;
  s.action = a;
  s.timeout_s = timeout;
  return s;
}

MissionStep gotoStep(const Vector3d& p, double yaw) {
  MissionStep s = step(MissionStep::Action::kGoTo);
  s.position = p;
  s.yaw = yaw;
  s.hold_s = 0.5;
  return s;
}

// Drives mission + supervisor with the jumping fake vehicle until the mission ends.
MissionStatus fly(Rig& rig, MissionSequencer& m, double max_s, std::vector<FlightState>* states = nullptr,
                  bool follow = true) {
  while (rig.t < max_s) {
    m.update(rig.t + kDt, rig.sup);
    rig.tick(follow);
    if (states && (states->empty() || states->back() != rig.sup.state())) states->push_back(rig.sup.state());
    if (m.status() == MissionStatus::kCompleted || m.status() == MissionStatus::kFailed) break;
  }
  return m.status();
}

TEST(MissionSequencer, TakeoffGotoLandCompletes) {
  MissionParams p;
  MissionStep takeoff = step(MissionStep::Action::kTakeoff);
  takeoff.height = 1.0;
  takeoff.hold_s = 0.5;
  p.steps = {takeoff, gotoStep({1.0, -1.0, 1.5}, 0.5), step(MissionStep::Action::kLand)};
  p.steps.back().hold_s = 0.0;
  kestrel::ParamCheck chk;
  p.validate(chk);
  ASSERT_TRUE(chk.ok()) << chk.summary();
  Rig rig;
  MissionSequencer m(p);
  EXPECT_EQ(m.status(), MissionStatus::kIdle);
  std::vector<FlightState> states;
  EXPECT_EQ(fly(rig, m, 60.0, &states), MissionStatus::kCompleted) << m.message();
  EXPECT_EQ(m.message(), "completed");
  EXPECT_EQ(m.currentStep(), 3u);
  EXPECT_EQ(rig.sup.state(), FlightState::kLanded);
  EXPECT_FALSE(rig.sup.armed());
  const std::vector<FlightState> expected = {FlightState::kLanded, FlightState::kTakingOff, FlightState::kFlying,
                                             FlightState::kLanding, FlightState::kLanded};
  EXPECT_EQ(states, expected);
  EXPECT_NEAR(rig.x.position.x(), 1.0, 1e-12) << "landed under the goto target";
  EXPECT_NEAR(rig.x.position.y(), -1.0, 1e-12);
}

TEST(MissionSequencer, RefusedStepFailsWithItsIndex) {
  MissionParams p;
  p.steps = {step(MissionStep::Action::kTakeoff), gotoStep({20.0, 0.0, 1.0}, 0.0), step(MissionStep::Action::kLand)};
  Rig rig;
  MissionSequencer m(p);
  EXPECT_EQ(fly(rig, m, 60.0), MissionStatus::kFailed);
  EXPECT_TRUE(contains(m.message(), "step 1")) << m.message();
  EXPECT_TRUE(contains(m.message(), "geofence")) << m.message();
  EXPECT_EQ(m.currentStep(), 1u);
  EXPECT_EQ(rig.sup.state(), FlightState::kFlying) << "the refused goto leaves the vehicle where it was";

  MissionParams p2;
  p2.steps = {step(MissionStep::Action::kLand)};
  Rig rig2;
  MissionSequencer m2(p2);
  EXPECT_EQ(fly(rig2, m2, 10.0), MissionStatus::kFailed);
  EXPECT_TRUE(contains(m2.message(), "step 0")) << m2.message();
  EXPECT_TRUE(contains(m2.message(), "land refused")) << m2.message();
}

TEST(MissionSequencer, StepThatNeverCompletesTimesOut) {
  MissionParams p;
  ASSERT_DOUBLE_EQ(p.start_delay_s, 0.5);
  p.steps = {step(MissionStep::Action::kTakeoff, 2.0)};
  Rig rig;
  MissionSequencer m(p);
  // The vehicle never leaves the ground (estimate frozen): the takeoff step is
  // issued at t = 0.5 s and fails at the first update with t - 0.5 > 2 s.
  double failed_at = -1.0;
  for (int k = 1; k <= 64 * 10; ++k) {
    const double t = k * kDt;
    const MissionStatus s = m.update(t, rig.sup);
    rig.sup.update(t, rig.x, kDt);
    if (t < 0.5) {
      ASSERT_EQ(s, MissionStatus::kIdle) << "t = " << t;
    } else if (t <= 2.5) {
      ASSERT_EQ(s, MissionStatus::kRunning) << "t = " << t;
    }
    if (s == MissionStatus::kFailed) {
      failed_at = t;
      break;
    }
  }
  EXPECT_EQ(failed_at, 2.5 + kDt);
  EXPECT_EQ(m.message(), "step 0: timed out after 2 s");
  EXPECT_EQ(rig.sup.state(), FlightState::kTakingOff);
}

// --- DelayLine ------------------------------------------------------------

TEST(DelayLine, ReturnsInitialThenValuePushedDelayTicksAgo) {
  kestrel::DelayLine<int> d(3, -1);
  EXPECT_EQ(d.delay(), 3u);
  EXPECT_EQ(d.push(10), -1);
  EXPECT_EQ(d.push(11), -1);
  EXPECT_EQ(d.push(12), -1);
  for (int i = 13; i < 30; ++i) EXPECT_EQ(d.push(i), i - 3) << "push " << i;
  kestrel::DelayLine<int> none(0, -1);
  EXPECT_EQ(none.push(5), 5);
  EXPECT_EQ(none.push(6), 6);
}

TEST(DelayLine, JitterDelaysEachValueWithinItsBoundAndNeverGoesBack) {
  // 5 ticks of delay plus 0..7 ticks of jitter, a value pushed every tick:
  // whatever the receiver holds at tick k was pushed between k - 12 and
  // k - 5; it never returns to an older value; overtaken values are counted;
  // the same seed gives the same arrivals.
  kestrel::DelayLine<int> a(5, -1, 7, 42), b(5, -1, 7, 42), c(5, -1, 7, 43);
  int last = -1;
  bool differs = false;
  int held_min_age = 100, held_max_age = -1;
  for (int k = 0; k < 2000; ++k) {
    const int held = a.push(k);
    EXPECT_EQ(b.push(k), held) << "same seed, tick " << k;
    differs = differs || c.push(k) != held;
    EXPECT_GE(held, last) << "tick " << k << ": went back from " << last << " to " << held;
    last = held;
    if (held >= 0) {
      held_min_age = std::min(held_min_age, k - held);
      held_max_age = std::max(held_max_age, k - held);
    } else {
      EXPECT_LT(k, 13) << "nothing arrived by tick " << k;
    }
  }
  EXPECT_EQ(held_min_age, 5);
  EXPECT_LE(held_max_age, 12);
  EXPECT_GT(a.overtaken(), 100) << "values overtaken in flight";
  EXPECT_TRUE(differs) << "another seed gives other arrivals";
}

// --- Step metrics --------------------------------------------------------

TEST(StepMetrics, AnalyseStepOnSyntheticResponse) {
  // Step at t = 1 s from (0, 0, 0) to (2, 0, 0), band 0.05 m. Samples every 10 ms:
  //   t in [1.00, 1.50): x = 0           (outside)
  //   t in [1.50, 2.00): x = 2.3         (15 % overshoot, outside)
  //   t in [2.00, 3.00): x = 1.9         (undershoot, outside)
  //   t = 3.00:          x = 2.06        (last sample outside the band)
  //   t in (3.00, 5.00]: (2.03, 0.03, 0) (0.0424 m from the goal, inside)
  // -> settling time 3.00 - 1.00 = 2.00 s, overshoot 0.3 / 2 = 0.15, final error 0.0424.
  std::vector<kestrel::TrajectorySample> s;
  s.push_back({0.5, Vector3d(9.0, 0.0, 0.0)});  // before the step: ignored
  for (int k = 0; k <= 400; ++k) {
    const double t = 1.0 + k / 100.0;
    Vector3d p;
    if (k < 50) p = {0.0, 0.0, 0.0};
    else if (k < 100) p = {2.3, 0.0, 0.0};
    else if (k < 200) p = {1.9, 0.0, 0.0};
    else if (k == 200) p = {2.06, 0.0, 0.0};
    else p = {2.03, 0.03, 0.0};
    s.push_back({t, p});
  }
  const kestrel::StepResponse r = kestrel::analyseStep(s, 1.0, Vector3d::Zero(), Vector3d(2.0, 0.0, 0.0), 0.05);
  EXPECT_NEAR(r.settling_time, 2.0, 1e-12);
  EXPECT_NEAR(r.overshoot, 0.15, 1e-12);
  EXPECT_NEAR(r.final_error, std::sqrt(0.03 * 0.03 * 2), 1e-12);

  // Ending outside the band: never settled.
  s.push_back({5.01, Vector3d(2.2, 0.0, 0.0)});
  EXPECT_EQ(kestrel::analyseStep(s, 1.0, Vector3d::Zero(), Vector3d(2.0, 0.0, 0.0), 0.05).settling_time, -1.0);
  // Inside the band from the start: settled at once; no overshoot.
  const std::vector<kestrel::TrajectorySample> calm = {{1.0, Vector3d(2.01, 0, 0)}, {1.5, Vector3d(1.99, 0, 0)}};
  const kestrel::StepResponse c = kestrel::analyseStep(calm, 1.0, Vector3d::Zero(), Vector3d(2.0, 0.0, 0.0), 0.05);
  EXPECT_EQ(c.settling_time, 0.0);
  EXPECT_NEAR(c.overshoot, 0.005, 1e-12);
}

TEST(StepMetrics, MaxDeviation) {
  const std::vector<kestrel::TrajectorySample> s = {
      {0.0, Vector3d(1.0, 1.0, 1.0)}, {0.1, Vector3d(4.0, 5.0, 1.0)}, {0.2, Vector3d(1.0, 1.0, 1.5)}};
  // Largest distance from (1, 1, 1): |(3, 4, 0)| = 5.
  EXPECT_DOUBLE_EQ(kestrel::maxDeviation(s, Vector3d(1.0, 1.0, 1.0)), 5.0);
  EXPECT_DOUBLE_EQ(kestrel::maxDeviation({}, Vector3d::Zero()), -1.0);
}

}  // namespace

namespace {

std::shared_ptr<const kestrel::Trajectory> helixAt(const Vector3d& start, double duration = 4.0) {
  kestrel::HelixParams h;
  h.center = start - Vector3d(1.0, 0.0, 0.0);  // start angle 0: start = center + (r, 0, 0)
  h.duration = duration;
  h.ramp_time = 1.0;
  return std::make_shared<kestrel::HelixTrajectory>(h);
}

// The texts the position node logs and answers with (ostream and
// std::to_string formatting of the numbers).
TEST(FlightSupervisor, AcceptedCommandsSayWhatTheyDo) {
  Rig landed;
  EXPECT_EQ(landed.sup.takeoff(1.25).message, "taking off to 1.25 m");
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  EXPECT_EQ(rig.sup.followTrajectory(helixAt(rig.sup.goal(), 12.5)).message, "following helix for 12.500000 s");
  EXPECT_EQ(rig.sup.goTo(rig.sup.goal(), 0.0).message, "goal accepted");
  EXPECT_EQ(rig.sup.land().message, "landing");
}

TEST(FlightSupervisor, TrajectoryOnlyWhileFlyingInTheFenceFromTheGoal) {
  for (FlightState s : kAllStates) {
    if (s == FlightState::kFlying) continue;
    Rig rig;
    rig.bringTo(s);
    const CommandResult r = rig.sup.followTrajectory(helixAt(rig.sup.goal()));
    EXPECT_FALSE(r.accepted) << toString(s);
    EXPECT_TRUE(contains(r.message, "only while flying")) << r.message;
  }
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  const Vector3d goal = rig.sup.goal();
  // Starts 1 m away from the goal: refused, nothing changes.
  CommandResult r = rig.sup.followTrajectory(helixAt(goal + Vector3d(1.0, 0.0, 0.0)));
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message, "from the current goal")) << r.message;
  // Climbs out of the fence (8 m ceiling): refused.
  kestrel::HelixParams tall;
  tall.center = goal - Vector3d(1.0, 0.0, 0.0);
  tall.climb_rate = 1.0;
  tall.duration = 20.0;
  r = rig.sup.followTrajectory(std::make_shared<kestrel::HelixTrajectory>(tall));
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message, "geofence")) << r.message;
  EXPECT_FALSE(rig.sup.followingTrajectory());
  EXPECT_EQ(rig.sup.goal(), goal);
  EXPECT_FALSE(rig.sup.followTrajectory(nullptr).accepted);
  // Accepted: followed, reference from the trajectory, then held at its end.
  const auto helix = helixAt(goal);
  r = rig.sup.followTrajectory(helix);
  ASSERT_TRUE(r.accepted) << r.message;
  rig.tick();
  EXPECT_TRUE(rig.sup.followingTrajectory());
  const double t0 = rig.t;
  for (int i = 0; i < 2000; ++i) rig.tick();
  const double tau = rig.t - t0;
  EXPECT_LT((rig.sup.reference().position - helix->at(tau).position).norm(), 1e-9) << "reference = trajectory(t - start)";
  EXPECT_LT((rig.sup.reference().acceleration - helix->at(tau).acceleration).norm(), 1e-9);
  for (int i = 0; i < 3000; ++i) rig.tick();
  EXPECT_FALSE(rig.sup.followingTrajectory()) << "done after its 4 s";
  EXPECT_LT((rig.sup.goal() - helix->at(helix->duration()).position).norm(), 1e-9) << "holds its end point";
  EXPECT_EQ(rig.sup.state(), FlightState::kFlying);
  // A go-to takes over from a trajectory at once.
  ASSERT_TRUE(rig.sup.followTrajectory(helixAt(rig.sup.goal())).accepted);
  rig.tick();
  ASSERT_TRUE(rig.sup.goTo(Vector3d(0.5, 0.5, 1.0), 0.0).accepted);
  rig.tick();
  EXPECT_FALSE(rig.sup.followingTrajectory());
}

// --- the flight envelope (flight_envelope.hpp) ---------------------------

std::shared_ptr<const kestrel::Trajectory> circle(const Vector3d& start, double radius, double rate, double ramp = 1.0) {
  kestrel::HelixParams h;
  h.center = start - Vector3d(radius, 0.0, 0.0);
  h.radius = radius;
  h.angular_rate = rate;
  h.climb_rate = 0.0;
  h.duration = 6.0;
  h.ramp_time = ramp;
  return std::make_shared<kestrel::HelixTrajectory>(h);
}

// The example: radius 0.5 m at 10 rad/s needs r w^2 = 50 m/s^2
// against the law's 6; it was accepted, flown at 75-80 degrees of tilt and
// into the ground. Refused, naming the limit and when it is passed.
TEST(FlightEnvelope, TheInfeasibleCircleIsRefusedNamingTheLimitAndTheTime) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  const Vector3d goal = rig.sup.goal();
  const CommandResult r = rig.sup.followTrajectory(circle(goal, 0.5, 10.0));
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message, "horizontal acceleration")) << r.message;
  EXPECT_TRUE(contains(r.message, "position.max_horizontal_accel 6 m/s^2")) << r.message;
  EXPECT_TRUE(contains(r.message, "at t = ")) << r.message;
  EXPECT_FALSE(rig.sup.followingTrajectory()) << "nothing changed";
  EXPECT_EQ(rig.sup.goal(), goal);
  // The same circle at 2 rad/s (2 m/s^2, 1 m/s) is flown.
  const CommandResult ok = rig.sup.followTrajectory(circle(goal, 0.5, 2.0));
  EXPECT_TRUE(ok.accepted) << ok.message;
}

TEST(FlightEnvelope, EachLimitIsCheckedAndNamed) {
  const auto gentle = circle(Vector3d(1.0, 0.0, 1.0), 1.0, 1.0);  // 1 m/s, 1 m/s^2 after the ramp
  kestrel::FlightEnvelope e;
  EXPECT_TRUE(kestrel::checkTrajectory(*gentle, e).ok) << kestrel::checkTrajectory(*gentle, e).why.c_str();
  EXPECT_EQ(kestrel::checkTrajectory(*gentle, e).checked, gentle.get());
  struct Case {
    const char* what;
    void (*tighten)(kestrel::FlightEnvelope&);
  };
  const Case cases[] = {
      {"supervisor.max_speed 0.5 m/s", [](kestrel::FlightEnvelope& x) { x.max_speed = 0.5; }},
      {"horizontal acceleration", [](kestrel::FlightEnvelope& x) { x.max_horizontal_accel = 0.5; }},
      {"tilt", [](kestrel::FlightEnvelope& x) { x.max_tilt = 0.05; }},  // atan(1 / 9.81) = 5.8 deg
      {"collective thrust", [](kestrel::FlightEnvelope& x) { x.max_thrust_accel = 9.0; }},
      {"body rate", [](kestrel::FlightEnvelope& x) { x.max_body_rate = 0.05; }},
      {"height 1 m", [](kestrel::FlightEnvelope& x) { x.min_height = 1.5; }},
      {"x 1 m at t = 0.00 s is above the geofence's 0.5 m", [](kestrel::FlightEnvelope& x) { x.fence_max = Vector3d(0.5, 5.0, 5.0); }},
  };
  for (const Case& c : cases) {
    kestrel::FlightEnvelope tight;
    c.tighten(tight);
    const kestrel::EnvelopeCheck v = kestrel::checkTrajectory(*gentle, tight);
    EXPECT_FALSE(v.ok) << c.what;
    EXPECT_TRUE(contains(v.why.c_str(), c.what)) << "expected '" << c.what << "' in: " << v.why.c_str();
  }
  kestrel::FlatReference down;
  down.acceleration = Vector3d(0.0, 0.0, -6.0);
  EXPECT_TRUE(contains(kestrel::checkReference(down, 0.0, e).why.c_str(), "downward acceleration 6 m/s^2"));
  down.position.x() = NAN;
  EXPECT_TRUE(contains(kestrel::checkReference(down, 0.0, e).why.c_str(), "non-finite"));
}

TEST(FlightEnvelope, NoTargetBelowTheMinimumFlightHeight) {
  Rig rig;
  EXPECT_FALSE(rig.sup.takeoff(0.1).accepted) << "a takeoff to 0.1 m";
  rig.bringTo(FlightState::kFlying);
  const Vector3d goal = rig.sup.goal();
  const CommandResult r = rig.sup.goTo(Vector3d(0.5, 0.5, 0.0), 0.0);  // the go-to at z = 0
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(contains(r.message, "minimum flight height")) << r.message;
  EXPECT_TRUE(contains(r.message, "use land")) << r.message;
  EXPECT_EQ(rig.sup.goal(), goal) << "goal unchanged";
  EXPECT_TRUE(rig.sup.goTo(Vector3d(0.5, 0.5, rig.params.min_flight_height), 0.0).accepted) << "at the minimum: accepted";
}

TEST(FlightSupervisor, GoalYawIsWrapped) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  ASSERT_TRUE(rig.sup.goTo(rig.sup.goal(), 1e6).accepted);
  EXPECT_NEAR(rig.sup.goalYaw(), std::remainder(1e6, 2.0 * M_PI), 1e-9);
  EXPECT_LE(std::abs(rig.sup.goalYaw()), M_PI);
  ASSERT_TRUE(rig.sup.goTo(rig.sup.goal(), 3.5 * M_PI).accepted);
  EXPECT_NEAR(rig.sup.goalYaw(), -0.5 * M_PI, 1e-12);
}

TEST(FlightEnvelope, AVerdictIsForItsOwnTrajectoryOnly) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  const auto a = circle(rig.sup.goal(), 0.5, 10.0), b = circle(rig.sup.goal(), 0.5, 2.0);
  const kestrel::EnvelopeCheck of_b = rig.sup.check(*b);
  ASSERT_TRUE(of_b.ok);
  const CommandResult r = rig.sup.followTrajectory(a, of_b);
  EXPECT_FALSE(r.accepted) << "b's verdict does not admit a";
  EXPECT_TRUE(rig.sup.followTrajectory(b, of_b).accepted);
}

TEST(EnvelopeMonitor, TiltPastTheLimitCancelsTheTrajectoryAndHolds) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  ASSERT_TRUE(rig.sup.followTrajectory(circle(rig.sup.goal(), 0.5, 2.0)).accepted);
  for (int i = 0; i < 64; ++i) rig.tick();
  ASSERT_TRUE(rig.sup.followingTrajectory());
  rig.x.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(1.15, Vector3d::UnitX()));  // 66 deg: the seed's gust
  for (int i = 0; i < 64; ++i) rig.tick(false);
  EXPECT_TRUE(rig.sup.followingTrajectory()) << "66 deg for 1 s: below the monitor's limit";
  EXPECT_EQ(rig.sup.envelopeEvents(), 0);
  rig.x.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(1.4, Vector3d::UnitX()));  // 80 deg
  const Vector3d here = rig.x.position;
  rig.tick(false);
  EXPECT_TRUE(rig.sup.followingTrajectory()) << "one update (1/64 s) is within monitor_time 0.2 s";
  for (int i = 0; i < 14; ++i) rig.tick(false);
  EXPECT_FALSE(rig.sup.followingTrajectory());
  EXPECT_EQ(rig.sup.goal(), here);
  EXPECT_EQ(rig.sup.state(), FlightState::kFlying);
  EXPECT_EQ(rig.sup.envelopeEvents(), 1);
  EXPECT_TRUE(contains(rig.sup.lastEnvelopeEvent().c_str(), "tilt 80 deg")) << rig.sup.lastEnvelopeEvent().c_str();
  for (int i = 0; i < 64; ++i) rig.tick(false);
  EXPECT_EQ(rig.sup.envelopeEvents(), 1) << "once per breach";
}

TEST(EnvelopeMonitor, OutsideTheFenceGoesBackInsideOnce) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  rig.x.position = Vector3d(rig.params.fence_max.x() + 0.5, 0.0, 1.0);  // blown out
  rig.tick(false);
  EXPECT_EQ(rig.sup.envelopeEvents(), 1);
  EXPECT_LE(rig.sup.goal().x(), rig.params.fence_max.x() - 0.1 + 1e-12) << "the nearest point 0.1 m inside";
  EXPECT_DOUBLE_EQ(rig.sup.goal().z(), 1.0);
  for (int i = 0; i < 10; ++i) rig.tick(false);
  EXPECT_EQ(rig.sup.envelopeEvents(), 1) << "once, on the way out";
  EXPECT_TRUE(contains(rig.sup.lastEnvelopeEvent().c_str(), "outside the geofence")) << rig.sup.lastEnvelopeEvent().c_str();
}

TEST(EnvelopeMonitor, GroundContactWhileFlyingLands) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  rig.x.position.z() = rig.params.ground_height;  // pushed onto the ground
  rig.x.velocity.setZero();
  rig.tick(false);
  rig.tick(false);
  EXPECT_EQ(rig.sup.state(), FlightState::kLanding);
  EXPECT_TRUE(contains(rig.sup.lastEnvelopeEvent().c_str(), "on the ground while flying"));
  for (int i = 0; i < 64 && rig.sup.state() != FlightState::kLanded; ++i) rig.tick();
  EXPECT_EQ(rig.sup.state(), FlightState::kLanded) << "then landed and disarmed";
}

TEST(FlightSupervisor, LandNowDescendsFastThenSlowsNearTheGround) {
  auto descent = [](bool now, double& fastest_high, double& fastest_low) {
    Rig rig;
    rig.bringTo(FlightState::kFlying);
    EXPECT_TRUE(rig.sup.goTo(Vector3d(0.0, 0.0, 3.0), 0.0).accepted);
    for (int i = 0; i < 64; ++i) rig.tick();
    EXPECT_TRUE((now ? rig.sup.landNow() : rig.sup.land()).accepted);
    fastest_high = fastest_low = 0.0;
    int n = 0;
    for (; n < 64 * 60 && rig.sup.state() != FlightState::kLanded; ++n) {
      rig.tick();
      const double above = rig.x.position.z() - rig.params.ground_height;
      // (the tick that crosses fast_descent_until still moves at the fast rate)
      if (above > rig.params.fast_descent_until + 0.05) fastest_high = std::max(fastest_high, -rig.x.velocity.z());
      if (above < rig.params.fast_descent_until - 0.05 && above > 0.01)
        fastest_low = std::max(fastest_low, -rig.x.velocity.z());
    }
    EXPECT_EQ(rig.sup.state(), FlightState::kLanded);
    return n * kDt;
  };
  double now_high, now_low, land_high, land_low;
  const double t_now = descent(true, now_high, now_low), t_land = descent(false, land_high, land_low);
  const kestrel::SupervisorParams p = shippedSupervisor();
  EXPECT_DOUBLE_EQ(now_high, p.fast_descent_rate) << "land_now: fast high up";
  EXPECT_DOUBLE_EQ(now_low, p.descent_rate) << "and touches down at the landing rate";
  EXPECT_DOUBLE_EQ(land_high, p.descent_rate);
  EXPECT_LT(t_now, 0.6 * t_land) << "land_now " << t_now << " s, land " << t_land << " s from 3 m";
}

}  // namespace


TEST(FlightSupervisor, AtGoalNeedsTheGoalYawToo) {
  Rig rig;
  rig.bringTo(FlightState::kFlying);
  ASSERT_TRUE(rig.sup.goTo(rig.sup.goal(), 1.0).accepted);
  const auto at_yaw = [&](double yaw) {
    rig.x.position = rig.sup.goal();
    rig.x.velocity.setZero();
    rig.x.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()));
    rig.tick(false);
    return rig.sup.atGoal();
  };
  EXPECT_FALSE(at_yaw(0.0)) << "at the position with yaw 0, goal yaw 1: not at the goal";
  EXPECT_FALSE(at_yaw(1.0 - 1.5 * rig.params.yaw_arrival_tolerance));
  EXPECT_TRUE(at_yaw(1.0 - 0.5 * rig.params.yaw_arrival_tolerance));
  ASSERT_TRUE(rig.sup.goTo(rig.sup.goal(), M_PI - 0.01).accepted);
  EXPECT_TRUE(at_yaw(-M_PI + 0.02)) << "0.03 rad away across +-pi: at the goal";
}

// A position controller restarted in flight (roslaunch respawn) takes the
// flight over from a fresh supervisor: holding where the vehicle is.
TEST(FlightSupervisor, ResumeInFlightOnlyFromAFreshStartAboveTheGround) {
  {
    Rig rig;
    const CommandResult r = rig.sup.resumeInFlight(Vector3d(0.5, -0.5, 1.2), 0.4);
    ASSERT_TRUE(r.accepted) << r.message;
    EXPECT_EQ(rig.sup.state(), FlightState::kFlying);
    EXPECT_TRUE(rig.sup.goal().isApprox(Vector3d(0.5, -0.5, 1.2)));
    EXPECT_DOUBLE_EQ(rig.sup.goalYaw(), 0.4);
    rig.x.position = Vector3d(0.5, -0.5, 1.2);
    rig.tick(false);
    EXPECT_TRUE(rig.sup.reference().position.isApprox(Vector3d(0.5, -0.5, 1.2))) << "the reference holds there, no jump";
    EXPECT_TRUE(rig.sup.armed());
    EXPECT_FALSE(rig.sup.resumeInFlight(Vector3d(0.0, 0.0, 1.0), 0.0).accepted) << "only once, from landed";
  }
  {
    Rig rig;
    const CommandResult r = rig.sup.resumeInFlight(Vector3d(0.0, 0.0, 0.5 * rig.params.min_flight_height), 0.0);
    EXPECT_FALSE(r.accepted);
    EXPECT_NE(std::string(r.message.c_str()).find("min_flight_height"), std::string::npos) << r.message;
    EXPECT_EQ(rig.sup.state(), FlightState::kLanded) << "nothing changed";
    EXPECT_FALSE(rig.sup.resumeInFlight(Vector3d(50.0, 0.0, 1.0), 0.0).accepted) << "outside the fence";
    EXPECT_FALSE(rig.sup.resumeInFlight(Vector3d(0.0, std::nan(""), 1.0), 0.0).accepted) << "not finite";
  }
  {
    Rig rig;
    rig.bringTo(FlightState::kFlying);
    EXPECT_FALSE(rig.sup.resumeInFlight(Vector3d(0.0, 0.0, 1.0), 0.0).accepted) << "a supervisor already flying";
  }
}
