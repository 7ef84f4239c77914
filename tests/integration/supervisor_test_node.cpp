// The flight supervisor over ROS (lockstep): every command in the states
// where it makes no sense is refused with a message and changes nothing;
// trajectories (start_trajectory) and hold work in flight; targets that are
// non-finite, outside the fence, below the minimum flight height or past the
// flight envelope (the infeasible circle) are refused naming the
// reason; land_now descends fast and touches down slowly.
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "flight_client.hpp"
#include "kestrel_msgs/StartTrajectory.h"

namespace {

FlightClient* client = nullptr;

class Supervisor : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { client = new FlightClient(); }
};

kestrel_msgs::StartTrajectory::Response start(const kestrel_msgs::StartTrajectory::Request& req) {
  kestrel_msgs::StartTrajectory srv;
  srv.request = req;
  client->callService("start_trajectory", srv);
  return srv.response;
}

// A circle of radius 0.5 m whose start point (angle 0) is p.
kestrel_msgs::StartTrajectory::Request circleFrom(const Eigen::Vector3d& p, double duration = 8.0) {
  kestrel_msgs::StartTrajectory::Request r;
  r.type = "circle";
  r.center.x = p.x() - 0.5;
  r.center.y = p.y();
  r.center.z = p.z();
  r.radius = 0.5;
  r.angular_rate = 0.8;
  r.duration = duration;
  r.ramp_time = 1.0;
  return r;
}

Eigen::Vector3d goal() {
  const auto g = client->status().goal;
  return {g.x, g.y, g.z};
}

TEST_F(Supervisor, A_CommandsThatMakeNoSenseWhileLanded) {
  ASSERT_TRUE(client->waitFor([] { return client->haveStatus(); }, 30.0));
  ASSERT_EQ(client->state(), "landed");
  const auto hold = client->trigger("hold");
  EXPECT_FALSE(hold.success);
  EXPECT_NE(hold.message.find("only while flying"), std::string::npos) << hold.message;
  const auto traj = start(circleFrom(Eigen::Vector3d(0, 0, 1)));
  EXPECT_FALSE(traj.accepted);
  EXPECT_NE(traj.message.find("only while flying"), std::string::npos) << traj.message;
  EXPECT_FALSE(client->goTo(1.0, 0.0, 1.0).accepted);
  EXPECT_FALSE(client->trigger("land").success);
  EXPECT_FALSE(client->trigger("disarm").success) << "disarm while landed";
  ASSERT_TRUE(client->waitSim(0.2));
  EXPECT_EQ(client->state(), "landed");
  EXPECT_FALSE(client->status().armed);
  // Arm: rotors at idle on the ground, then disarm.
  ASSERT_TRUE(client->trigger("arm").success);
  ASSERT_TRUE(client->waitState("armed", 2.0)) << "got " << client->state();
  ASSERT_TRUE(client->waitSim(1.0));
  EXPECT_TRUE(client->status().armed);
  EXPECT_LT(client->position().z(), 0.01) << "armed stays on the ground";
  EXPECT_FALSE(client->goTo(1.0, 0.0, 1.0).accepted) << "goto while armed on the ground";
  EXPECT_FALSE(client->trigger("arm").success) << "arm while armed";
  ASSERT_TRUE(client->trigger("disarm").success);
  ASSERT_TRUE(client->waitState("landed", 2.0));
  ASSERT_TRUE(client->waitSim(0.5));
  for (double w : client->rotorSpeeds()) EXPECT_LT(w, 1.0) << "disarmed: rotors stopped";
}

TEST_F(Supervisor, B_TrajectoryHoldAndRefusalsInFlight) {
  ASSERT_TRUE(client->trigger("takeoff").success);
  ASSERT_TRUE(client->waitState("taking_off", 2.0) || client->state() == "flying");
  EXPECT_FALSE(client->trigger("takeoff").success) << "takeoff while taking off";
  EXPECT_FALSE(start(circleFrom(goal())).accepted) << "trajectory while taking off";
  ASSERT_TRUE(client->waitState("flying", 15.0));
  ASSERT_TRUE(client->waitSim(1.0));
  const Eigen::Vector3d g0 = goal();

  // Refusals: nothing changes.
  kestrel_msgs::StartTrajectory::Request bad = circleFrom(g0);
  bad.center.x = std::numeric_limits<double>::quiet_NaN();
  auto r = start(bad);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("circle.center"), std::string::npos) << r.message;
  bad = circleFrom(g0);
  bad.radius = 0.5;
  bad.center.x = g0.x() - 0.5;
  bad.center.z = g0.z() + 20.0;  // outside the 8 m fence (and far from the goal)
  bad.radius = 0.5;
  r = start(bad);
  EXPECT_FALSE(r.accepted) << r.message;
  bad = circleFrom(g0);
  bad.type = "spiral";
  r = start(bad);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("not known"), std::string::npos) << r.message;
  kestrel_msgs::StartTrajectory::Request snap;
  snap.type = "minimum_snap";
  snap.waypoints.resize(3);
  snap.segment_times = {2.0};  // two segments need two times
  r = start(snap);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("segment_times"), std::string::npos) << r.message;
  // The infeasible circle: 0.5 m at 10 rad/s needs 50 m/s^2.
  kestrel_msgs::StartTrajectory::Request fast = circleFrom(g0);
  fast.angular_rate = 10.0;
  r = start(fast);
  EXPECT_FALSE(r.accepted) << r.message;
  EXPECT_NE(r.message.find("horizontal acceleration"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("position.max_horizontal_accel"), std::string::npos) << r.message;
  // The other limits along a trajectory, each named with the time it is first exceeded.
  auto quinticBy = [&](double dx, double dz, double duration) {
    kestrel_msgs::StartTrajectory::Request q;
    q.type = "quintic";
    q.waypoints.resize(2);
    q.waypoints[0].x = g0.x(), q.waypoints[0].y = g0.y(), q.waypoints[0].z = g0.z();
    q.waypoints[1].x = g0.x() + dx, q.waypoints[1].y = g0.y(), q.waypoints[1].z = g0.z() + dz;
    q.duration = duration;
    return q;
  };
  const struct {
    double dx, dz, duration;
    const char* limit;
  } limits[] = {
      {12.0, 0.0, 10.0, "geofence"},             // slow, but it ends outside the fence
      {9.0, 0.0, 3.0, "supervisor.max_speed"},   // 5.6 m/s peak, 5.8 m/s^2
      {0.0, 2.0, 1.0, "position.max_up_accel"},  // 11.5 m/s^2 up, 3.8 m/s
      {0.0, -0.6, 0.5, "position.max_down_accel"},
      {1.153, -0.734, 1.1, "position.max_tilt"},  // 5.5 m/s^2 across while 3.5 down: 41 deg, every other limit kept
      {0.05, 0.0, 0.3, "supervisor.max_body_rate"},  // 111 m/s^3 at the start: 11 rad/s; 3.2 m/s^2
      // (the rotors' collective thrust cannot be the first limit with the
      // shipped ones: max_up_accel binds first; FlightEnvelope.EachLimitIsCheckedAndNamed)
  };
  for (const auto& l : limits) {
    r = start(quinticBy(l.dx, l.dz, l.duration));
    EXPECT_FALSE(r.accepted) << l.limit << ": " << r.message;
    EXPECT_NE(r.message.find(l.limit), std::string::npos) << "expected the refusal to name " << l.limit << ": " << r.message;
    if (std::string(l.limit) != "geofence")
      EXPECT_NE(r.message.find("at t = "), std::string::npos) << "and when: " << r.message;
  }
  // The go-to at z = 0 in flight.
  const auto low = client->goTo(g0.x(), g0.y(), 0.0);
  EXPECT_FALSE(low.accepted) << low.message;
  EXPECT_NE(low.message.find("minimum flight height"), std::string::npos) << low.message;
  EXPECT_EQ(goal(), g0) << "refusals change nothing";
  EXPECT_EQ(client->state(), "flying");

  // A circle: the vehicle leaves the start and stays on the circle.
  const kestrel_msgs::StartTrajectory::Request circle = circleFrom(g0);
  r = start(circle);
  ASSERT_TRUE(r.accepted) << r.message;
  ASSERT_TRUE(client->waitSim(1.5));  // past the 1 s ramp
  const double t0 = ros::Time::now().toSec();
  ASSERT_TRUE(client->waitSim(3.0));
  double worst = 0.0;
  for (const auto& s : client->samplesSince(t0))
    worst = std::max(worst, std::abs(std::hypot(s.position.x() - circle.center.x, s.position.y() - circle.center.y) - 0.5));
  EXPECT_LT(worst, 0.05) << "max distance from the 0.5 m circle [m]";
  EXPECT_GT((client->position() - g0).norm(), 0.2) << "it moved along the circle";

  // Hold: stops where it is.
  const double called = ros::Time::now().toSec();
  const auto h = client->trigger("hold");
  const double answered = ros::Time::now().toSec();
  ASSERT_TRUE(h.success) << h.message;
  ASSERT_TRUE(client->waitSim(2.0));
  EXPECT_LT((client->position() - goal()).norm(), 0.1) << "2 s after hold, distance from the hold goal [m]";
  // The hold goal is where the vehicle was at the tick the hold took: the
  // ground truth around the call (ROS time and the truth reach this test
  // with their own delays, so the last sample seen is not that tick's).
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& s : client->samplesSince(called - 0.1))
    if (s.t <= answered + 0.1) nearest = std::min(nearest, (s.position - goal()).norm());
  EXPECT_LT(nearest, 0.05) << "distance from the hold goal to the nearest ground-truth sample around the call [m]";

  // Quintic back to the takeoff point.
  kestrel_msgs::StartTrajectory::Request q;
  q.type = "quintic";
  q.waypoints.resize(2);
  const Eigen::Vector3d from = goal();
  q.waypoints[0].x = from.x();
  q.waypoints[0].y = from.y();
  q.waypoints[0].z = from.z();
  q.waypoints[1].x = g0.x();
  q.waypoints[1].y = g0.y();
  q.waypoints[1].z = g0.z();
  q.duration = 3.0;
  r = start(q);
  ASSERT_TRUE(r.accepted) << r.message;
  ASSERT_TRUE(client->waitSim(4.0));
  EXPECT_LT((client->position() - g0).norm(), 0.03) << "at the quintic's end";
  EXPECT_EQ(client->state(), "flying");
  EXPECT_FALSE(client->trigger("disarm").success) << "disarm in flight";
  EXPECT_EQ(client->state(), "flying");
  ASSERT_TRUE(client->trigger("land").success);
  ASSERT_TRUE(client->waitState("landed", 15.0));
}

// land_now from 2.5 m: down at the fast rate, slowing near the ground,
// landed and disarmed (docs/safety.md).
TEST_F(Supervisor, C_LandNowDescendsFastAndTouchesDownSlowly) {
  ASSERT_TRUE(client->trigger("takeoff").success);
  ASSERT_TRUE(client->waitState("flying", 15.0));
  const Eigen::Vector3d p = client->position();
  ASSERT_TRUE(client->goTo(p.x(), p.y(), 2.5).accepted);
  ASSERT_TRUE(client->waitSim(5.0));
  const double called = ros::Time::now().toSec();
  const auto r = client->trigger("land_now");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(client->waitState("landed", 15.0));
  const double landed = ros::Time::now().toSec();
  // Descent speed between ground-truth samples (50 Hz).
  const auto samples = client->samplesSince(called);
  double fastest = 0.0, touchdown = 0.0;
  for (size_t i = 1; i < samples.size(); ++i) {
    const double dt = samples[i].t - samples[i - 1].t;
    if (dt <= 0.0) continue;
    const double down = (samples[i - 1].position.z() - samples[i].position.z()) / dt;
    fastest = std::max(fastest, down);
    if (samples[i].position.z() < 0.1) touchdown = std::max(touchdown, down);
  }
  ASSERT_GT(samples.size(), 50u) << "ground truth over the descent";
  EXPECT_GT(fastest, 0.8) << "fast descent [m/s] (fast_descent_rate 1.0)";
  EXPECT_LT(fastest, 1.3) << "but not a fall [m/s]";
  EXPECT_LT(touchdown, 0.6) << "speed in the last 0.1 m [m/s] (descent_rate 0.4)";
  EXPECT_LT(landed - called, 5.5) << "from 2.5 m to landed [s] (land at 0.4 m/s alone takes > 6 s)";
}

// The commands that make the vehicle safe have a thread of their own: an
// emergency stop sent while a slow request (a 32-segment minimum-snap
// trajectory of 320 s: its solve and its envelope check) is being served is
// answered first.
TEST_F(Supervisor, D_EmergencyStopIsNotHeldUpByASlowRequest) {
  ASSERT_TRUE(client->trigger("takeoff").success);
  ASSERT_TRUE(client->waitState("flying", 15.0));
  const Eigen::Vector3d g = goal();
  kestrel_msgs::StartTrajectory::Request slow;
  slow.type = "minimum_snap";
  for (int i = 0; i <= 32; ++i) {
    geometry_msgs::Point p;
    p.x = g.x() + 0.3 * std::sin(0.5 * i);
    p.y = g.y() + 0.3 * (1.0 - std::cos(0.5 * i));
    p.z = g.z();
    slow.waypoints.push_back(p);
  }
  slow.segment_times.assign(32, 10.0);
  std::atomic<int> order{0};
  int trajectory_answered = 0, stop_answered = 0;
  std::thread t([&] {
    start(slow);
    trajectory_answered = ++order;
  });
  ros::WallDuration(0.02).sleep();  // the slow request is in (it takes > 40 ms to serve)
  const auto r = client->trigger("emergency_stop");
  stop_answered = ++order;
  t.join();
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(stop_answered, 1) << "the emergency stop was answered after the trajectory request";
  EXPECT_EQ(trajectory_answered, 2);
  ASSERT_TRUE(client->waitState("emergency", 2.0));
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "supervisor_test"); }
