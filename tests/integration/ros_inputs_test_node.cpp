// The standard ROS inputs of the position controller (lockstep; docs/
// architecture.md "ROS interface"): takeoff_to reaches the height; a
// command/pose go-to settles; rviz's 2D Nav Goal, on the topic the shipped
// rviz config sets, goes to the point at the goal's height with the arrow's
// yaw; a MultiDOFJointTrajectory is flown through its points at their
// times; cmd_vel flies the commanded velocity and holds after its timeout;
// the fly action reports feedback and succeeds, and a cancel holds where
// the vehicle was. Every kind of bad input is refused with the goal kept and
// the status's refusal counter up by one.
#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>

#include "flight_client.hpp"
#include "kestrel_msgs/FlightStatus.h"
#include "kestrel_msgs/FlyAction.h"
#include "kestrel_msgs/Takeoff.h"

namespace {

FlightClient* client = nullptr;
const double kNan = std::numeric_limits<double>::quiet_NaN();

class RosInputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { client = new FlightClient(); }
};

Eigen::Vector3d goal() {
  const auto g = client->status().goal;
  return {g.x, g.y, g.z};
}
uint32_t refused() { return client->status().refused; }
std::string str(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

template <typename M>
ros::Publisher publisher(const std::string& topic) {
  ros::Publisher p = client->nh().advertise<M>(topic, 10);
  EXPECT_TRUE(client->waitFor([&] { return p.getNumSubscribers() > 0; }, 30.0)) << "nobody subscribes to " << topic;
  return p;
}

// Sends `send`, then expects the refusal counter up by exactly one, the
// goal (and velocity mode) unchanged and the status message to name `says`.
void expectRefused(const std::function<void()>& send, const std::string& says, const std::string& what) {
  ASSERT_TRUE(client->waitSim(0.2));
  const uint32_t before = refused();
  const Eigen::Vector3d g = goal();
  const std::string state = client->state();
  send();
  EXPECT_TRUE(client->waitFor([&] { return refused() > before; }, 3.0))
      << what << ": expected the refusal counter to go from " << before << " to " << before + 1 << ", got " << refused();
  ASSERT_TRUE(client->waitSim(0.3));
  EXPECT_EQ(refused(), before + 1) << what;
  EXPECT_EQ(goal(), g) << what << ": goal expected " << str(g) << ", got " << str(goal());
  EXPECT_EQ(client->state(), state) << what;
  EXPECT_FALSE(client->status().velocity_mode) << what;
  EXPECT_NE(client->status().message.find(says), std::string::npos)
      << what << ": expected the status message to name '" << says << "', got: " << client->status().message;
}

geometry_msgs::PoseStamped pose(double x, double y, double z, double yaw, const std::string& frame = "world") {
  geometry_msgs::PoseStamped p;
  p.header.frame_id = frame;
  p.pose.position.x = x;
  p.pose.position.y = y;
  p.pose.position.z = z;
  p.pose.orientation.w = std::cos(yaw / 2);
  p.pose.orientation.z = std::sin(yaw / 2);
  return p;
}

kestrel_msgs::Takeoff::Response takeoffTo(double height, double duration) {
  kestrel_msgs::Takeoff srv;
  srv.request.height = height;
  srv.request.duration = duration;
  client->callService("takeoff_to", srv);
  return srv.response;
}

// The SetGoal tool's topic in the rviz config (the line after "Class: rviz/SetGoal").
std::string navGoalTopic() {
  std::string path;
  ros::NodeHandle("~").getParam("rviz_config", path);
  std::ifstream f(path);
  std::string line;
  bool in_tool = false;
  while (std::getline(f, line)) {
    if (line.find("Class: rviz/SetGoal") != std::string::npos) in_tool = true;
    else if (in_tool && line.find("Topic:") != std::string::npos) return line.substr(line.find("Topic:") + 7);
    else if (in_tool && line.find("- Class:") != std::string::npos) break;
  }
  ADD_FAILURE() << "no rviz/SetGoal tool with a Topic in " << path;
  return "";
}

trajectory_msgs::MultiDOFJointTrajectoryPoint tpoint(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                                                    double yaw) {
  trajectory_msgs::MultiDOFJointTrajectoryPoint k;
  geometry_msgs::Transform tr;
  tr.translation.x = p.x(), tr.translation.y = p.y(), tr.translation.z = p.z();
  tr.rotation.w = std::cos(yaw / 2), tr.rotation.z = std::sin(yaw / 2);
  k.transforms.push_back(tr);
  geometry_msgs::Twist tw;
  tw.linear.x = v.x(), tw.linear.y = v.y(), tw.linear.z = v.z();
  k.velocities.push_back(tw);
  k.accelerations.push_back(geometry_msgs::Twist());
  k.time_from_start = ros::Duration(t);
  return k;
}

// The ground truth at sim time t, interpolated between its 50 Hz samples
// (NaN when t is not between two of them).
Eigen::Vector3d truthAt(double t) {
  const auto s = client->samplesSince(t - 0.1);
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i - 1].t <= t && s[i].t >= t && s[i].t > s[i - 1].t) {
      const double w = (t - s[i - 1].t) / (s[i].t - s[i - 1].t);
      return (1.0 - w) * s[i - 1].position + w * s[i].position;
    }
  return Eigen::Vector3d::Constant(kNan);
}

TEST_F(RosInputs, A_TakeoffToReachesTheHeightBadOnesRefused) {
  ASSERT_TRUE(client->waitFor([] { return client->haveStatus(); }, 30.0));
  ASSERT_EQ(client->state(), "landed");
  auto pose_pub = publisher<geometry_msgs::PoseStamped>("command/pose");
  auto vel_pub = publisher<geometry_msgs::Twist>("cmd_vel");
  // While landed: a go-to and a velocity are refused by the supervisor, counted.
  expectRefused([&] { pose_pub.publish(pose(1, 0, 1, 0)); }, "goto needs flying", "command/pose while landed");
  geometry_msgs::Twist tw;
  tw.linear.x = 0.2;
  expectRefused([&] { vel_pub.publish(tw); }, "velocity mode needs flying", "cmd_vel while landed");
  // takeoff_to: each bad height and duration, the limit named.
  const struct {
    double height, duration;
    const char* says;
  } bad[] = {{0.0, 3.0, "height must be a finite number > 0"},
             {kNan, 3.0, "height must be a finite number > 0"},
             {20.0, 30.0, "outside the geofence"},
             {1.5, 0.5, "supervisor.climb_accel"},
             {1.5, -2.0, "duration must be in [0, 600]"},
             {1.5, kNan, "duration must be in [0, 600]"}};
  for (const auto& b : bad) {
    const uint32_t before = refused();
    const auto r = takeoffTo(b.height, b.duration);
    EXPECT_FALSE(r.success) << b.height << " m in " << b.duration << " s";
    EXPECT_NE(r.message.find(b.says), std::string::npos) << "expected '" << b.says << "', got: " << r.message;
    EXPECT_TRUE(client->waitFor([&] { return refused() == before + 1; }, 2.0))
        << "refusals: expected " << before + 1 << ", got " << refused();
  }
  EXPECT_EQ(client->state(), "landed");
  // 1.5 m in 4 s: the climb reference is at 1.5 m 4 s after the call.
  const double called = ros::Time::now().toSec();
  const auto r = takeoffTo(1.5, 4.0);
  ASSERT_TRUE(r.success) << r.message;
  // 2 s in, the 4 s climb (cruising at 0.44 m/s) is at 0.78 m; a climb at
  // the default climb_rate (0.6 m/s) would be at 1.14 m. (The call's
  // wall-clock transit can only make it lower, never higher.)
  ASSERT_TRUE(client->waitSim(2.0));
  const double mid = client->position().z();
  EXPECT_LT(mid, 1.0) << "2 s into a 4 s climb to 1.5 m";
  EXPECT_GT(mid, 0.05) << "it climbs";
  ASSERT_TRUE(client->waitState("flying", 10.0)) << "got " << client->state();
  const double flying = ros::Time::now().toSec();
  EXPECT_GT(flying - called, 3.9) << "flying after " << flying - called << " s: the climb takes 4 s";
  ASSERT_TRUE(client->waitSim(1.0));
  EXPECT_NEAR(client->position().z(), 1.5, 0.03) << "height after takeoff_to(1.5 m, 4 s)";
  EXPECT_NEAR(goal().z(), 1.5, 1e-9);
  EXPECT_FALSE(client->trigger("takeoff").success) << "the Trigger takeoff is refused in flight";
}

TEST_F(RosInputs, B_CommandPoseGoToSettlesBadOnesRefused) {
  auto pub = publisher<geometry_msgs::PoseStamped>("command/pose");
  pub.publish(pose(0.8, 0.5, 1.2, 0.8));
  ASSERT_TRUE(client->waitFor([] { return (goal() - Eigen::Vector3d(0.8, 0.5, 1.2)).norm() < 1e-9; }, 2.0))
      << "goal " << str(goal());
  EXPECT_NEAR(client->status().goal_yaw, 0.8, 1e-9);
  ASSERT_TRUE(client->waitFor([] { return client->status().at_goal; }, 8.0)) << "not at the goal 8 s later";
  ASSERT_TRUE(client->waitSim(1.0));
  EXPECT_LT((client->position() - Eigen::Vector3d(0.8, 0.5, 1.2)).norm(), 0.05) << str(client->position());
  expectRefused([&] { pub.publish(pose(0, 0, 1, 0, "map")); }, "header.frame_id: must be 'world' (got 'map')", "frame map");
  expectRefused([&] { pub.publish(pose(0, 0, 1, 0, "")); }, "header.frame_id: must be 'world' (got '')", "empty frame");
  auto zero = pose(0, 0, 1, 0);
  zero.pose.orientation.w = 0.0;
  expectRefused([&] { pub.publish(zero); }, "pose.orientation: must be a unit quaternion", "zero quaternion");
  auto scaled = pose(0, 0, 1, 0);
  scaled.pose.orientation.w = 2.0;
  expectRefused([&] { pub.publish(scaled); }, "pose.orientation: must be a unit quaternion", "norm-2 quaternion");
  expectRefused([&] { pub.publish(pose(kNan, 0, 1, 0)); }, "must be finite", "NaN x");
  expectRefused([&] { pub.publish(pose(20.0, 0, 1, 0)); }, "outside the geofence", "outside the fence");
  expectRefused([&] { pub.publish(pose(0.0, 0, 0.05, 0)); }, "minimum flight height", "below the minimum height");
}

TEST_F(RosInputs, C_NavGoalAtTheGoalsHeightWithTheArrowsYaw) {
  const std::string topic = navGoalTopic();
  ASSERT_EQ(topic, "/ardrone/move_base_simple/goal") << "the rviz config's 2D Nav Goal topic";
  auto pub = publisher<geometry_msgs::PoseStamped>(topic);
  const double z = goal().z();
  pub.publish(pose(0.2, -0.4, 0.0, -1.0));  // rviz puts the arrow on the ground
  ASSERT_TRUE(client->waitFor([&] { return (goal() - Eigen::Vector3d(0.2, -0.4, z)).norm() < 1e-9; }, 2.0))
      << "goal expected " << str(Eigen::Vector3d(0.2, -0.4, z)) << ", got " << str(goal());
  EXPECT_NEAR(client->status().goal_yaw, -1.0, 1e-9);
  ASSERT_TRUE(client->waitFor([] { return client->status().at_goal; }, 8.0));
  expectRefused([&] { pub.publish(pose(0, 0, 0, 0, "")); }, "move_base_simple/goal refused", "nav goal, empty frame");
}

TEST_F(RosInputs, D_TrajectoryThroughItsPointsBadOnesRefused) {
  auto pub = publisher<trajectory_msgs::MultiDOFJointTrajectory>("command/trajectory");
  ASSERT_TRUE(client->waitSim(1.0));
  const Eigen::Vector3d g0 = goal();
  trajectory_msgs::MultiDOFJointTrajectory tr;
  tr.header.frame_id = "world";
  const Eigen::Vector3d p1 = g0 + Eigen::Vector3d(0.6, 0.0, 0.0), p2 = g0 + Eigen::Vector3d(0.6, 0.6, 0.2),
                        p3 = g0 + Eigen::Vector3d(0.0, 0.6, 0.0);
  tr.points = {tpoint(2.0, p1, {0.2, 0.3, 0.0}, -1.0), tpoint(4.0, p2, {-0.3, 0.2, 0.0}, -0.5),
               tpoint(6.0, p3, Eigen::Vector3d::Zero(), 0.0)};
  pub.publish(tr);
  ASSERT_TRUE(client->waitFor([] { return client->status().trajectory_time >= 0.0; }, 2.0)) << "not following it";
  const auto s = client->status();
  const double t0 = s.reference_time - s.trajectory_time;  // the trajectory's start, sim time
  ASSERT_TRUE(client->waitTruthPast(t0 + 6.5, 10.0)) << "no ground truth past the trajectory's end";
  // The truth at each knot's time, against the point. Tolerance 1 cm: the
  // chain tracked these knots within 2.4 mm (measured, lockstep, the
  // AR.Drone's shipped gains; the tracking error at up to 0.5 m/s and 1 m/s^2
  // with the predictor compensating the latency), so 1 cm is four times that
  // and still a tenth of what a wrongly timed knot (0.1 s late at 0.3 m/s:
  // 3 cm) or a missed one would give.
  const Eigen::Vector3d knots[] = {g0, p1, p2, p3};
  const double times[] = {0.0, 2.0, 4.0, 6.0};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d got = truthAt(t0 + times[i]);
    EXPECT_LT((got - knots[i]).norm(), 0.01) << "point " << i << " at t0 + " << times[i] << " s: expected "
                                            << str(knots[i]) << ", got " << str(got) << " ("
                                            << (got - knots[i]).norm() * 1000 << " mm off)";
    std::cout << "[ros_inputs] trajectory point " << i << ": " << (got - knots[i]).norm() * 1000 << " mm off\n";
  }
  ASSERT_TRUE(client->waitFor([] { return client->status().trajectory_time < 0.0; }, 2.0));
  EXPECT_LT((goal() - p3).norm(), 1e-9) << "holds the last point: " << str(goal());
  EXPECT_NEAR(client->status().goal_yaw, 0.0, 1e-9);
  ASSERT_TRUE(client->waitFor([] { return client->status().at_goal; }, 5.0));

  // Bad trajectories, one fault each.
  const Eigen::Vector3d g = goal();
  auto good = [&] {
    trajectory_msgs::MultiDOFJointTrajectory t;
    t.header.frame_id = "world";
    t.points = {tpoint(2.0, g + Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d::Zero(), 0.0),
                tpoint(4.0, g, Eigen::Vector3d::Zero(), 0.0)};
    return t;
  };
  auto b = good();
  b.header.frame_id = "map";
  expectRefused([&] { pub.publish(b); }, "header.frame_id: must be 'world'", "trajectory frame map");
  b = good();
  b.points[1].time_from_start = ros::Duration(2.0);
  expectRefused([&] { pub.publish(b); }, "points[1].time_from_start: must be strictly increasing", "equal times");
  b = good();
  b.points[0].transforms[0].translation.y = kNan;
  expectRefused([&] { pub.publish(b); }, "points[0].position", "NaN position");
  b = good();
  b.points[1].transforms[0].rotation.w = 0.0;
  b.points[1].transforms[0].rotation.z = 0.0;
  expectRefused([&] { pub.publish(b); }, "points[1].transforms[0].rotation: must be a unit quaternion", "zero quaternion");
  b = good();
  b.points[1].velocities[0].linear.x = 0.5;
  expectRefused([&] { pub.publish(b); }, "must be at rest", "last point moving");
  b = good();
  b.points[0].transforms.clear();
  expectRefused([&] { pub.publish(b); }, "points[0].transforms: needs exactly one entry", "no transform");
  b = good();
  b.points[0].transforms[0].translation.x = 20.0;  // slowly (0.5 m/s at most), but outside
  b.points[0].time_from_start = ros::Duration(60.0);
  b.points[1].time_from_start = ros::Duration(120.0);
  expectRefused([&] { pub.publish(b); }, "geofence", "outside the fence");
  b = good();
  b.points[0].time_from_start = ros::Duration(0.1);  // 0.3 m in 0.1 s
  expectRefused([&] { pub.publish(b); }, "exceeds supervisor.max_body_rate", "past the envelope");
  b = good();
  b.points.clear();
  expectRefused([&] { pub.publish(b); }, "points: needs at least one point", "no points");

  // A single point at 0 s: go there.
  b = good();
  b.points = {tpoint(0.0, g + Eigen::Vector3d(-0.3, 0, 0.1), Eigen::Vector3d::Zero(), 0.4)};
  pub.publish(b);
  ASSERT_TRUE(client->waitFor([&] { return (goal() - (g + Eigen::Vector3d(-0.3, 0, 0.1))).norm() < 1e-9; }, 2.0))
      << "single point: goal " << str(goal());
  EXPECT_NEAR(client->status().goal_yaw, 0.4, 1e-9);
  ASSERT_TRUE(client->waitFor([] { return client->status().at_goal; }, 8.0));
}

// Five points, flown as the smooth trajectory through them (piecewise quintic
// Hermite, the node's): the truth against that trajectory, sampled from the
// status (the reference the controller tracks, for reference_time), RMSE
// under 3 cm (the bound).
TEST_F(RosInputs, D2_FivePointTrajectoryFlownWithinThreeCentimetresRmse) {
  auto pub = publisher<trajectory_msgs::MultiDOFJointTrajectory>("command/trajectory");
  ASSERT_TRUE(client->waitFor([] { return client->status().at_goal; }, 10.0));
  std::mutex m;
  std::vector<std::pair<double, Eigen::Vector3d>> reference;  // (reference_time, reference) while it follows
  ros::Subscriber sub = client->nh().subscribe<kestrel_msgs::FlightStatus>(
      "status", 1000, [&](const kestrel_msgs::FlightStatus::ConstPtr& st) {
        if (st->trajectory_time < 0.0) return;
        std::lock_guard<std::mutex> l(m);
        reference.emplace_back(st->reference_time, Eigen::Vector3d(st->reference.x, st->reference.y, st->reference.z));
      });
  const Eigen::Vector3d g0 = goal();
  trajectory_msgs::MultiDOFJointTrajectory tr;
  tr.header.frame_id = "world";
  tr.points = {tpoint(1.5, g0 + Eigen::Vector3d(0.5, 0.0, 0.1), {0.2, 0.2, 0.0}, 0.0),
               tpoint(3.0, g0 + Eigen::Vector3d(0.5, 0.5, 0.2), {-0.2, 0.2, 0.0}, 0.3),
               tpoint(4.5, g0 + Eigen::Vector3d(0.0, 0.6, 0.1), {-0.2, -0.2, 0.0}, 0.6),
               tpoint(6.0, g0 + Eigen::Vector3d(-0.3, 0.3, 0.0), {0.1, -0.2, 0.0}, 0.3),
               tpoint(7.5, g0 + Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.0)};
  pub.publish(tr);
  ASSERT_TRUE(client->waitFor([] { return client->status().trajectory_time >= 0.0; }, 2.0)) << "not following it";
  ASSERT_TRUE(client->waitFor([] { return client->status().trajectory_time < 0.0; }, 12.0)) << "did not end";
  sub.shutdown();
  double last = 0.0;
  {
    std::lock_guard<std::mutex> l(m);
    if (!reference.empty()) last = reference.back().first;
  }
  ASSERT_TRUE(client->waitTruthPast(last + 0.1, 5.0)) << "the truth of the last reference times is not in";
  std::lock_guard<std::mutex> l(m);
  ASSERT_GT(reference.size(), 60u) << "status samples of the reference over 7.5 s (10 Hz)";
  double sum = 0.0, worst = 0.0;
  for (const auto& r : reference) {
    const double e = (truthAt(r.first) - r.second).norm();
    sum += e * e;
    worst = std::max(worst, e);
  }
  const double rmse = std::sqrt(sum / static_cast<double>(reference.size()));
  std::cout << "[ros_inputs] five-point trajectory: RMSE " << rmse * 1000 << " mm, max " << worst * 1000 << " mm over "
            << reference.size() << " samples\n";
  EXPECT_LT(rmse, 0.03) << "RMSE of the truth against the smooth trajectory through the five points [m]";
  EXPECT_LT((goal() - g0).norm(), 1e-9) << "holds the last point";
}

TEST_F(RosInputs, E_CmdVelFliesTheVelocityThenHolds) {
  auto pub = publisher<geometry_msgs::Twist>("cmd_vel");
  ASSERT_TRUE(client->waitSim(1.0));
  geometry_msgs::Twist tw;
  tw.linear.x = 0.4;
  tw.linear.y = -0.2;
  double t1 = 0.0;
  Eigen::Vector3d x1;
  const double start = ros::Time::now().toSec();
  double sent = 0.0;  // sim time of the last command
  while (ros::Time::now().toSec() < start + 4.0) {  // commands every 0.05 s of sim time for 4 s
    sent = ros::Time::now().toSec();
    pub.publish(tw);
    ASSERT_TRUE(client->waitSim(0.05));
    if (t1 == 0.0 && ros::Time::now().toSec() > start + 1.5) {
      const auto s = client->samplesSince(0.0);
      t1 = s.back().t;
      x1 = s.back().position;
    }
  }
  EXPECT_TRUE(client->status().velocity_mode);
  const auto s = client->samplesSince(0.0);
  const double t2 = s.back().t;
  const Eigen::Vector3d x2 = s.back().position;
  const Eigen::Vector3d v = (x2 - x1) / (t2 - t1);
  EXPECT_LT((v - Eigen::Vector3d(0.4, -0.2, 0.0)).norm(), 0.03)
      << "mean velocity over " << t2 - t1 << " s: expected (0.4, -0.2, 0), got " << str(v);
  // Commands stop: cmd_vel_timeout (the scenario's 2 s) after the last one
  // arrived it holds where it is. The command's wall-clock transit only
  // delays that (in sim time), so the status that first says so is at least
  // the timeout after the send, less its 0.1 s period.
  const double timeout = ros::NodeHandle("~").param("cmd_vel_timeout", 0.5);
  ASSERT_TRUE(client->waitFor([] { return !client->status().velocity_mode; }, timeout + 2.0))
      << "still in velocity mode " << timeout + 2.0 << " s after the last command";
  const double ended = client->status().header.stamp.toSec();
  EXPECT_GE(ended - sent, timeout - 0.1) << "velocity mode ended " << ended - sent << " s after the last command";
  const Eigen::Vector3d hold = goal();
  ASSERT_TRUE(client->waitSim(3.0));
  EXPECT_EQ(goal(), hold) << "the hold goal stays";
  // The hold point is where the vehicle was when it timed out: on the ground
  // truth between the last command and the status that said so.
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& p : client->samplesSince(sent))
    if (p.t <= ended + 0.05) nearest = std::min(nearest, (p.position - hold).norm());
  EXPECT_LT(nearest, 0.02) << "hold " << str(hold) << ": nearest ground truth between the last command and the hold "
                           << nearest << " m away";
  EXPECT_LT((client->position() - hold).norm(), 0.05) << "holding: " << str(client->position()) << " vs " << str(hold);
  // Bad velocities.
  tw.linear.x = kNan;
  expectRefused([&] { pub.publish(tw); }, "linear must be finite", "NaN linear.x");
  tw.linear.x = 0.0;
  tw.angular.z = std::numeric_limits<double>::infinity();
  expectRefused([&] { pub.publish(tw); }, "angular.z must be a finite number", "infinite yaw rate");
}

// cmd_vel at 0.5 m/s for 2 s, then a stop (a zero command, as a teleop
// sends when released): the vehicle moves 1 m (the reference accelerates
// and brakes at supervisor.cmd_vel_accel, symmetric, so the distance is
// speed x time) within 5 cm, and once the commands stop (cmd_vel_timeout)
// it holds there. Run by cmd_vel_realtime.test in realtime: the commands'
// 2 s are wall-clock seconds, as a user's are (in lockstep a command's
// wall-clock transit is ~14x longer in sim time, which blurs the 2 s).
TEST_F(RosInputs, G_CmdVelHalfMetrePerSecondForTwoSecondsMovesOneMetreThenHolds) {
  if (!ros::NodeHandle("~").param("realtime", false)) GTEST_SKIP() << "run in realtime (cmd_vel_realtime.test)";
  auto pub = publisher<geometry_msgs::Twist>("cmd_vel");
  ASSERT_TRUE(client->waitFor([] { return client->status().at_goal; }, 10.0));
  ASSERT_TRUE(client->waitSim(1.0));
  const Eigen::Vector3d start = client->position();
  geometry_msgs::Twist tw;
  tw.linear.x = 0.5;
  const ros::WallTime from = ros::WallTime::now();
  while ((ros::WallTime::now() - from).toSec() < 2.0) {  // 50 Hz, as a teleop
    pub.publish(tw);
    ros::WallDuration(0.02).sleep();
  }
  tw.linear.x = 0.0;
  pub.publish(tw);
  const double timeout = ros::NodeHandle("~").param("cmd_vel_timeout", 0.5);
  ASSERT_TRUE(client->waitFor([] { return !client->status().velocity_mode; }, timeout + 3.0)) << "still in velocity mode";
  const Eigen::Vector3d hold = goal();
  ASSERT_TRUE(client->waitSim(3.0));
  const Eigen::Vector3d moved = client->position() - start;
  std::cout << "[ros_inputs] cmd_vel 0.5 m/s for 2 s: moved " << str(moved) << " m; holding "
            << (client->position() - hold).norm() * 1000 << " mm from the hold point\n";
  EXPECT_LT((moved - Eigen::Vector3d(1.0, 0.0, 0.0)).norm(), 0.05) << "expected to move (1, 0, 0) m, moved " << str(moved);
  EXPECT_EQ(goal(), hold) << "the hold goal stays";
  EXPECT_LT((client->position() - hold).norm(), 0.05) << "holding: " << str(client->position()) << " vs " << str(hold);
  EXPECT_EQ(client->state(), "flying");
}

TEST_F(RosInputs, F_FlyActionFeedbackResultAndCancel) {
  actionlib::SimpleActionClient<kestrel_msgs::FlyAction> ac(client->nh(), "fly", false);
  ASSERT_TRUE(client->waitFor([&] { return ac.isServerConnected(); }, 30.0)) << "no fly action server";
  std::mutex m;
  std::vector<kestrel_msgs::FlyFeedback> feedback;
  auto onFeedback = [&](const kestrel_msgs::FlyFeedbackConstPtr& f) {
    std::lock_guard<std::mutex> l(m);
    feedback.push_back(*f);
  };
  auto done = [&] { return ac.getState().isDone(); };
  const Eigen::Vector3d g = goal();
  kestrel_msgs::FlyGoal go;
  go.type = kestrel_msgs::FlyGoal::GOTO;
  go.position.x = g.x() + 1.0;
  go.position.y = g.y();
  go.position.z = g.z() + 0.3;
  go.yaw = 0.5;
  ac.sendGoal(go, {}, {}, onFeedback);
  ASSERT_TRUE(client->waitFor(done, 15.0)) << "no result 15 s later";
  EXPECT_EQ(ac.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << ac.getState().toString() << ": "
                                                                       << ac.getResult()->message;
  EXPECT_TRUE(ac.getResult()->success) << ac.getResult()->message;
  EXPECT_LT(ac.getResult()->final_error, 0.05) << "final error [m]";
  {
    std::lock_guard<std::mutex> l(m);
    ASSERT_GT(feedback.size(), 5u) << "feedback at 10 Hz over a 2 s plan";
    // At least 10 Hz of sim time: one per status, every 0.1 s and at each
    // change, from the first (time_left: the whole plan) to the end.
    const double plan = feedback.front().time_left;
    std::cout << "[ros_inputs] fly action: " << feedback.size() << " feedback messages over a " << plan
              << " s plan (" << (feedback.size() - 1) / plan << " per s)\n";
    EXPECT_GE(static_cast<double>(feedback.size() - 1), 10.0 * plan - 1.0)
        << "feedback at 10 Hz or more: " << feedback.size() << " messages over " << plan << " s";
    double last = -1.0;
    for (const auto& f : feedback) {
      EXPECT_GE(f.progress, last) << "progress goes forward";
      EXPECT_GE(f.time_left, 0.0);
      EXPECT_LT(f.tracking_error, 0.1) << "tracking error [m]";
      last = f.progress;
    }
    EXPECT_NEAR(feedback.back().progress, 1.0, 1e-9);
    EXPECT_LT(feedback.front().progress, 0.3);
    feedback.clear();
  }
  EXPECT_LT((goal() - Eigen::Vector3d(go.position.x, go.position.y, go.position.z)).norm(), 1e-9);

  // A trajectory goal, cancelled halfway: it holds where it was.
  const Eigen::Vector3d a = goal();
  kestrel_msgs::FlyGoal traj;
  traj.type = kestrel_msgs::FlyGoal::TRAJECTORY;
  traj.trajectory.header.frame_id = "world";
  traj.trajectory.points = {tpoint(3.0, a + Eigen::Vector3d(-0.6, 0.6, 0.0), {-0.3, 0.0, 0.0}, 0.0),
                            tpoint(6.0, a + Eigen::Vector3d(-1.2, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.0)};
  ac.sendGoal(traj, {}, {}, onFeedback);
  ASSERT_TRUE(client->waitSim(2.5));
  ASSERT_FALSE(done()) << ac.getState().toString();
  {
    std::lock_guard<std::mutex> l(m);
    ASSERT_FALSE(feedback.empty());
    EXPECT_GT(feedback.back().progress, 0.2);
    EXPECT_LT(feedback.back().progress, 0.6);
    EXPECT_GT(feedback.back().time_left, 2.5);
  }
  const double cancelled = ros::Time::now().toSec();
  ac.cancelGoal();
  ASSERT_TRUE(client->waitFor(done, 3.0));
  const double answered = ros::Time::now().toSec();
  EXPECT_EQ(ac.getState(), actionlib::SimpleClientGoalState::PREEMPTED) << ac.getState().toString();
  EXPECT_FALSE(ac.getResult()->success);
  EXPECT_NE(ac.getResult()->message.find("cancelled: holding here"), std::string::npos) << ac.getResult()->message;
  EXPECT_TRUE(client->waitFor([] { return client->status().trajectory_time < 0.0; }, 1.0)) << "the trajectory ended";
  const Eigen::Vector3d hold = goal();
  ASSERT_TRUE(client->waitSim(3.0));  // (and the ground truth of the cancel's time is in)
  EXPECT_EQ(goal(), hold);
  // The hold point is where the vehicle was at the tick the cancel took: the
  // ground truth between the call and its result (lockstep runs ~10x real
  // time, so the cancel's wall-clock transit is a few tenths of sim time).
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& s : client->samplesSince(cancelled - 0.1))
    if (s.t <= answered + 0.1) nearest = std::min(nearest, (s.position - hold).norm());
  EXPECT_LT(nearest, 0.02) << "hold " << str(hold) << ": nearest ground truth around the cancel " << nearest
                           << " m away (truth samples from " << cancelled - 0.1 << " s: "
                           << client->samplesSince(cancelled - 0.1).size() << "; result at " << answered << " s)";

  EXPECT_LT((client->position() - hold).norm(), 0.05) << "holding near where it was: " << str(client->position());

  // Refused goals: aborted with the reason, counted, nothing changed.
  const auto expectAborted = [&](const kestrel_msgs::FlyGoal& bad, const std::string& says) {
    const uint32_t before = refused();
    const Eigen::Vector3d kept = goal();
    ac.sendGoal(bad);
    ASSERT_TRUE(client->waitFor(done, 3.0));
    EXPECT_EQ(ac.getState(), actionlib::SimpleClientGoalState::ABORTED) << ac.getState().toString();
    EXPECT_NE(ac.getResult()->message.find(says), std::string::npos)
        << "expected '" << says << "', got: " << ac.getResult()->message;
    EXPECT_TRUE(client->waitFor([&] { return refused() == before + 1; }, 2.0))
        << "refusals: expected " << before + 1 << ", got " << refused();
    EXPECT_EQ(goal(), kept);
  };
  kestrel_msgs::FlyGoal bad = go;
  bad.type = 7;
  expectAborted(bad, "type 7 is not known");
  bad = go;
  bad.position.x = 30.0;
  expectAborted(bad, "outside the geofence");
  bad = go;
  bad.yaw = kNan;
  expectAborted(bad, "finite");
  bad = traj;
  bad.trajectory.header.frame_id = "";
  expectAborted(bad, "header.frame_id");
  ASSERT_TRUE(client->trigger("land").success);
  ASSERT_TRUE(client->waitState("landed", 20.0));
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "ros_inputs_test"); }
