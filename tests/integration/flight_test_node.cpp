// Lockstep flight of the AR.Drone through the ROS interface: takeoff and
// hover at 1 m, a 1 m go-to step, refusal of a non-finite goal, landing.
// With ~report_file set, writes the measured figures as JSON (scripts/bench).
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <vector>

#include <ros/topic.h>
#include <std_msgs/String.h>

#include "flight_client.hpp"
#include "kestrel_msgs/EscTelemetry.h"

namespace {

struct Figures {
  double hover_max_error_m{-1};
  double step_settling_s{-1};
  double step_overshoot_pct{-1};
  double step_final_error_m{-1};
};
Figures figures;

class Flight : public ::testing::Test {
 protected:
  static FlightClient* client;
  static void SetUpTestSuite() { client = new FlightClient(); }
};
FlightClient* Flight::client = nullptr;

TEST_F(Flight, A_TakeoffAndHoldOneMetre) {
  ASSERT_TRUE(client->waitFor([] { return client->haveStatus(); }, 30.0)) << "no status from position_controller";
  // The attitude law flying is the one the scenario YAML selects.
  std::string expected = "quaternion_pd";
  ros::param::get("~expected_law", expected);
  const auto law = ros::topic::waitForMessage<std_msgs::String>("attitude/law", client->nh(), ros::Duration(30.0));
  ASSERT_TRUE(law) << "no attitude/law from the attitude controller";
  EXPECT_EQ(law->data, expected);
  EXPECT_EQ(client->state(), "landed");
  const auto r = client->trigger("takeoff");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(client->waitState("flying", 15.0)) << "expected state flying after takeoff, got " << client->state();
  ASSERT_TRUE(client->waitSim(1.0));
  // ESC telemetry over the hover: 50 Hz in sim time, every field per rotor.
  std::mutex m;
  std::vector<kestrel_msgs::EscTelemetry> telemetry;
  ros::NodeHandle nh("/ardrone");
  ros::Subscriber sub = nh.subscribe<kestrel_msgs::EscTelemetry>(
      "esc/telemetry", 1000, [&](const kestrel_msgs::EscTelemetry::ConstPtr& t) {
        std::lock_guard<std::mutex> lock(m);
        telemetry.push_back(*t);
      });
  const double t0 = ros::Time::now().toSec();
  ASSERT_TRUE(client->waitSim(5.0));
  sub.shutdown();
  {
    std::lock_guard<std::mutex> lock(m);
    ASSERT_GT(telemetry.size(), 2u) << "no ESC telemetry";
    const double span = telemetry.back().header.stamp.toSec() - telemetry.front().header.stamp.toSec();
    EXPECT_NEAR((telemetry.size() - 1) / span, 50.0, 1.0) << "ESC telemetry rate [Hz, sim time]";
    const kestrel_msgs::EscTelemetry& t = telemetry.back();
    EXPECT_EQ(t.mode, "speed");
    EXPECT_TRUE(t.armed);
    EXPECT_FALSE(t.watchdog_tripped);
    for (const auto* v : {&t.thrust_setpoint, &t.speed_setpoint, &t.thrust_estimate, &t.axial_velocity_estimate,
                          &t.speed, &t.power, &t.command})
      EXPECT_EQ(v->size(), 4u);
    double total = 0.0;
    for (const double x : t.thrust_estimate) total += x;
    EXPECT_NEAR(total, 0.335 * 9.81, 0.05) << "hover: the ESCs' thrust estimates sum to the weight [N]";
  }
  const auto samples = client->samplesSince(t0);
  ASSERT_GT(samples.size(), 200u) << "too few ground-truth samples over 5 s";
  figures.hover_max_error_m = kestrel::maxDeviation(samples, Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_LT(figures.hover_max_error_m, 0.02) << "hover: max |p - (0,0,1)| over 5 s, expected < 0.02 m";
}

TEST_F(Flight, B_GoToStepSettles) {
  ASSERT_EQ(client->state(), "flying");
  const Eigen::Vector3d start(0.0, 0.0, 1.0), goal(1.0, 0.0, 1.0);
  const double t0 = ros::Time::now().toSec();
  const auto r = client->goTo(goal.x(), goal.y(), goal.z());
  ASSERT_TRUE(r.accepted) << r.message;
  ASSERT_TRUE(client->waitSim(5.0));
  const kestrel::StepResponse s = kestrel::analyseStep(client->samplesSince(t0), t0, start, goal, 0.05);
  figures.step_settling_s = s.settling_time;
  figures.step_overshoot_pct = 100.0 * s.overshoot;
  figures.step_final_error_m = s.final_error;
  EXPECT_GE(s.settling_time, 0.0) << "never settled within 5 cm; final error " << s.final_error << " m";
  EXPECT_LT(s.settling_time, 3.0) << "settling time into the 5 cm band, expected < 3 s";
  EXPECT_LT(s.overshoot, 0.20) << "overshoot, expected < 20 %";
}

// estimate/odometry's twist.angular is the estimate's body rate (the rate of
// its attitude): on a 0.6 rad yaw turn, the yaw it integrates to against the
// simulator's true body rate's (each message's rate over the time to the next).
TEST_F(Flight, B2_EstimateOdometryCarriesTheBodyRate) {
  ASSERT_EQ(client->state(), "flying");
  struct Turned {
    double yaw{0.0}, last_t{-1.0}, last_rate{0.0}, first_t{-1.0};
    int messages{0};
    std::string what() const {
      return std::to_string(messages) + " messages over [" + std::to_string(first_t) + ", " + std::to_string(last_t) + "] s";
    }
  };
  std::mutex m;
  Turned truth, estimate;
  auto integrate = [&m](Turned& into) {
    return [&m, &into](const nav_msgs::Odometry::ConstPtr& o) {
      std::lock_guard<std::mutex> l(m);
      const double t = o->header.stamp.toSec();
      if (into.last_t >= 0.0 && t > into.last_t) into.yaw += into.last_rate * (t - into.last_t);
      if (into.first_t < 0.0) into.first_t = t;
      ++into.messages;
      into.last_t = t;
      into.last_rate = o->twist.twist.angular.z;
    };
  };
  ros::Subscriber a = client->nh().subscribe<nav_msgs::Odometry>("ground_truth/odometry", 1000, integrate(truth));
  ros::Subscriber b = client->nh().subscribe<nav_msgs::Odometry>("estimate/odometry", 1000, integrate(estimate));
  ASSERT_TRUE(client->waitFor([&] {
    std::lock_guard<std::mutex> l(m);
    return truth.messages > 0 && estimate.messages > 0;
  }, 30.0)) << "no odometry: truth " << truth.what() << ", estimate " << estimate.what();
  const auto r = client->goTo(1.0, 0.0, 1.0, 0.6);
  ASSERT_TRUE(r.accepted) << r.message;
  ASSERT_TRUE(client->waitSim(4.0));
  std::lock_guard<std::mutex> l(m);
  EXPECT_NEAR(truth.yaw, 0.6, 0.1) << "yaw turned by the true body rate [rad]; " << truth.what();
  EXPECT_NEAR(estimate.yaw, truth.yaw, 0.1) << "yaw turned by estimate/odometry's angular.z against the truth's; "
                                            << estimate.what() << "; truth " << truth.what();
}

TEST_F(Flight, C_NonFiniteGoalRefusedGoalKept) {
  const auto before = client->status().goal;
  const auto r = client->goTo(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0);
  EXPECT_FALSE(r.accepted) << "a NaN goal must be refused";
  EXPECT_NE(r.message.find("finite"), std::string::npos) << "refusal message should say why: " << r.message;
  const auto r2 = client->goTo(0.0, std::numeric_limits<double>::infinity(), 1.0);
  EXPECT_FALSE(r2.accepted) << "an infinite goal must be refused";
  // Same through the topic interface.
  ros::Publisher pub = client->nh().advertise<geometry_msgs::PoseStamped>("goal", 1, true);
  geometry_msgs::PoseStamped g;
  g.header.frame_id = "world";
  g.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  g.pose.position.z = 1.0;
  g.pose.orientation.w = 1.0;
  pub.publish(g);
  ASSERT_TRUE(client->waitSim(1.0));
  // A zero quaternion (no rotation at all) and an empty frame_id: refused,
  // no longer taken silently as yaw 0 and the world frame.
  g.pose.position.x = 0.5;
  g.pose.orientation.w = 0.0;
  pub.publish(g);
  // The refusal reaches the status on the ROS side (wall time) while
  // lockstep runs about 10x: wait for it, up to 10 s of sim time.
  auto says = [](const char* what) {
    return client->waitFor([what] { return client->status().message.find(what) != std::string::npos; }, 10.0);
  };
  EXPECT_TRUE(says("orientation")) << client->status().message;
  g.pose.orientation.w = 1.0;
  g.header.frame_id = "";
  pub.publish(g);
  EXPECT_TRUE(says("frame_id")) << client->status().message;
  const auto after = client->status().goal;
  EXPECT_DOUBLE_EQ(after.x, before.x);
  EXPECT_DOUBLE_EQ(after.y, before.y);
  EXPECT_DOUBLE_EQ(after.z, before.z);
  EXPECT_EQ(client->state(), "flying");
  EXPECT_LT((client->position() - Eigen::Vector3d(before.x, before.y, before.z)).norm(), 0.05)
      << "vehicle left its goal after a refused command";
}

TEST_F(Flight, D_LandStopsMotorsOnGround) {
  const auto r = client->trigger("land");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(client->waitState("landed", 15.0)) << "expected landed, got " << client->state();
  ASSERT_TRUE(client->waitSim(1.0));
  EXPECT_NEAR(client->position().z(), 0.0, 1e-6) << "vehicle must rest on the ground";
  for (double w : client->rotorSpeeds()) EXPECT_LT(w, 1.0) << "rotor still turning after landing [rad/s]";
  EXPECT_FALSE(client->status().armed);
}

}  // namespace

int main(int argc, char** argv) {
  return runRosTests(argc, argv, "flight_test", [] {
    return ReportJson{{"hover_max_error_m", figures.hover_max_error_m},
                      {"step_settling_s", figures.step_settling_s},
                      {"step_overshoot_pct", figures.step_overshoot_pct},
                      {"step_final_error_m", figures.step_final_error_m}};
  });
}
