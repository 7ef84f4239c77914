// Issue 7's integration test: the demo flight at 50 ms of total latency
// (tests/integration/scenarios/latency50.yaml: 25 ms motion capture, 25 ms
// uplink, nominal model 5 % off), through the five nodes in lockstep. The
// demo's legs (take off to 1 m, then (1, 0, 1), (1, 1, 1.2), (0, 1, 0.8) and
// back to the start) are flown as quintic point-to-point trajectories (seed
// 003), so the reference is smooth and the error is the tracking error: the
// vehicle's true position at the time each reference is for (the
// supervisor's status carries both). Once with the predictor compensating,
// then, with predictor/set_compensation off, the same legs again.
// With ~report_file set, writes the figures as JSON.
#include <geometry_msgs/Point.h>
#include <geometry_msgs/PoseStamped.h>
#include <kestrel_msgs/FlightStatus.h>
#include <visualization_msgs/MarkerArray.h>
#include <kestrel_msgs/StartTrajectory.h>
#include <std_msgs/Float64.h>
#include <std_srvs/SetBool.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "flight_client.hpp"

namespace {

struct ReferenceSample {
  double t;
  Eigen::Vector3d position;
};

struct PassFigures {
  double max_error_m{-1.0};
  double rmse_m{-1.0};
  int samples{0};
};
PassFigures with_predictor, without_predictor;

class Latency : public ::testing::Test {
 protected:
  static FlightClient* client;
  static ros::Subscriber status_sub;
  static std::mutex m;
  static std::vector<ReferenceSample> references;
  static ros::Subscriber latency_sub;
  static std::vector<std::pair<double, double>> latencies;  // sim time received, estimate/latency [s]
  static void SetUpTestSuite() {
    client = new FlightClient();
    status_sub = client->nh().subscribe("status", 1000, &Latency::onStatus);
    latency_sub = client->nh().subscribe("estimate/latency", 1000, &Latency::onLatency);
  }
  static void onLatency(const std_msgs::Float64::ConstPtr& l) {
    std::lock_guard<std::mutex> lock(m);
    latencies.emplace_back(ros::Time::now().toSec(), l->data);
  }
  static void onStatus(const kestrel_msgs::FlightStatus::ConstPtr& s) {
    std::lock_guard<std::mutex> lock(m);
    references.push_back({s->reference_time, Eigen::Vector3d(s->reference.x, s->reference.y, s->reference.z)});
  }

  static geometry_msgs::Point point(const Eigen::Vector3d& p) {
    geometry_msgs::Point q;
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
    return q;
  }

  // Flies the demo's legs as quintics and returns the tracking figures over
  // them (references from the first leg's start to 1 s after the last one).
  static PassFigures flyDemoLegs() {
    const std::vector<Eigen::Vector3d> legs = {
        {0.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, {1.0, 1.0, 1.2}, {0.0, 1.0, 0.8}, {0.0, 0.0, 1.0}};
    const double leg_time = 2.5;  // 1 m in 2.5 s: 0.75 m/s at the quintic's middle
    const double start = ros::Time::now().toSec();
    for (size_t i = 0; i + 1 < legs.size(); ++i) {
      kestrel_msgs::StartTrajectory srv;
      srv.request.type = "quintic";
      srv.request.duration = leg_time;
      srv.request.waypoints = {point(legs[i]), point(legs[i + 1])};
      EXPECT_TRUE(client->callService("start_trajectory", srv));
      EXPECT_TRUE(srv.response.accepted) << "leg " << i << ": " << srv.response.message;
      EXPECT_TRUE(client->waitSim(leg_time + 0.5));
    }
    EXPECT_TRUE(client->waitSim(1.0));
    const double end = ros::Time::now().toSec();
    std::vector<ReferenceSample> refs;
    {
      std::lock_guard<std::mutex> lock(m);
      for (const ReferenceSample& r : references)
        if (r.t > start + 0.05 && r.t < end - 0.05) refs.push_back(r);
    }
    const std::vector<kestrel::TrajectorySample> truth = client->samplesSince(start - 1.0);
    PassFigures f;
    double sq = 0.0;
    for (const ReferenceSample& r : refs) {
      // The true position at the reference's time, linearly interpolated.
      auto it = std::lower_bound(truth.begin(), truth.end(), r.t,
                                 [](const kestrel::TrajectorySample& s, double t) { return s.t < t; });
      if (it == truth.begin() || it == truth.end()) continue;
      const auto& b = *it;
      const auto& a = *(it - 1);
      const double w = b.t > a.t ? (r.t - a.t) / (b.t - a.t) : 0.0;
      const Eigen::Vector3d p = (1.0 - w) * a.position + w * b.position;
      const double e = (p - r.position).norm();
      f.max_error_m = std::max(f.max_error_m, e);
      sq += e * e;
      ++f.samples;
    }
    f.rmse_m = f.samples > 0 ? std::sqrt(sq / f.samples) : -1.0;
    return f;
  }
};
FlightClient* Latency::client = nullptr;
ros::Subscriber Latency::status_sub;
std::mutex Latency::m;
std::vector<ReferenceSample> Latency::references;
ros::Subscriber Latency::latency_sub;
std::vector<std::pair<double, double>> Latency::latencies;

TEST_F(Latency, A_WithThePredictorTheDemoLegsStayWithinFiveCentimetres) {
  ASSERT_TRUE(client->waitFor([] { return client->haveStatus(); }, 30.0)) << "no status from position_controller";
  const auto r = client->trigger("takeoff");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(client->waitState("flying", 15.0)) << "expected flying after takeoff, got " << client->state();
  ASSERT_TRUE(client->waitSim(2.0));
  with_predictor = flyDemoLegs();
  ASSERT_GT(with_predictor.samples, 100) << "reference samples compared";
  EXPECT_LT(with_predictor.max_error_m, 0.05) << "largest tracking error with the predictor at 50 ms [m]";
}

TEST_F(Latency, B_WithoutItTheSameLegsAreMeasurablyWorse) {
  ASSERT_GT(with_predictor.samples, 0) << "the first pass did not fly";
  std_srvs::SetBool off;
  off.request.data = false;
  ASSERT_TRUE(client->callService("predictor/set_compensation", off));
  ASSERT_TRUE(off.response.success) << off.response.message;
  ASSERT_TRUE(client->waitSim(3.0));  // settle at the start point on the uncompensated state
  without_predictor = flyDemoLegs();
  ASSERT_GT(without_predictor.samples, 100);
  EXPECT_EQ(client->state(), "flying") << "the uncompensated flight is slower to settle, not lost";
  EXPECT_GT(without_predictor.max_error_m, 2.0 * with_predictor.max_error_m)
      << "without the predictor: max " << without_predictor.max_error_m << " m, with it " << with_predictor.max_error_m
      << " m";
  EXPECT_GT(without_predictor.rmse_m, 2.0 * with_predictor.rmse_m)
      << "without the predictor: RMSE " << without_predictor.rmse_m << " m, with it " << with_predictor.rmse_m << " m";
  std::cout << "latency 50 ms, demo legs: with the predictor max " << with_predictor.max_error_m << " m, RMSE "
            << with_predictor.rmse_m << " m; without max " << without_predictor.max_error_m << " m, RMSE "
            << without_predictor.rmse_m << " m" << std::endl;
}

TEST_F(Latency, C_TheDelayedMeasurementAndTheHorizonAreDrawn) {
  // What rviz shows beside the truth, over one more leg with the
  // compensation back on: mocap/pose is the truth of its time stamp (25 ms
  // old when it arrives, not the present pose), and the horizon markers are
  // an arrow from the newest delayed measurement to the prediction,
  // labelled with the horizon (25 ms measurement + 25 ms uplink, plus up to
  // one 5 ms sample interval).
  std_srvs::SetBool on;
  on.request.data = true;
  ASSERT_TRUE(client->callService("predictor/set_compensation", on));
  ASSERT_TRUE(client->waitSim(1.0));
  std::mutex lock;
  std::vector<ReferenceSample> poses;
  visualization_msgs::MarkerArray horizon;
  bool have_horizon = false;
  ros::Subscriber pose_sub = client->nh().subscribe<geometry_msgs::PoseStamped>(
      "mocap/pose", 1000, [&](const geometry_msgs::PoseStamped::ConstPtr& p) {
        std::lock_guard<std::mutex> l(lock);
        poses.push_back({p->header.stamp.toSec(), Eigen::Vector3d(p->pose.position.x, p->pose.position.y, p->pose.position.z)});
      });
  ros::Subscriber horizon_sub = client->nh().subscribe<visualization_msgs::MarkerArray>(
      "estimate/horizon_markers", 10, [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
        std::lock_guard<std::mutex> l(lock);
        horizon = *m;
        have_horizon = true;
      });
  // The subscriptions connect in wall time while lockstep runs at about 10x:
  // wait for the first pose, or a slow connection leaves the leg unrecorded.
  const ros::WallTime connect_by = ros::WallTime::now() + ros::WallDuration(10.0);
  for (;;) {
    {
      std::lock_guard<std::mutex> l(lock);
      if (!poses.empty()) break;
    }
    ASSERT_LT(ros::WallTime::now(), connect_by) << "no mocap/pose within 10 s of subscribing";
    ros::WallDuration(0.001).sleep();
  }
  const double start = ros::Time::now().toSec();
  kestrel_msgs::StartTrajectory leg;
  leg.request.type = "quintic";
  leg.request.duration = 2.5;
  leg.request.waypoints = {point(Eigen::Vector3d(0.0, 0.0, 1.0)), point(Eigen::Vector3d(1.0, 0.0, 1.0))};
  ASSERT_TRUE(client->callService("start_trajectory", leg));
  ASSERT_TRUE(leg.response.accepted) << leg.response.message;
  ASSERT_TRUE(client->waitSim(3.0));
  pose_sub.shutdown();
  horizon_sub.shutdown();
  const std::vector<kestrel::TrajectorySample> truth = client->samplesSince(start - 1.0);
  auto truthAt = [&](double t, Eigen::Vector3d& p) {
    auto it = std::lower_bound(truth.begin(), truth.end(), t,
                               [](const kestrel::TrajectorySample& s, double x) { return s.t < x; });
    if (it == truth.begin() || it == truth.end()) return false;
    const double w = it->t > (it - 1)->t ? (t - (it - 1)->t) / (it->t - (it - 1)->t) : 0.0;
    p = (1.0 - w) * (it - 1)->position + w * it->position;
    return true;
  };
  std::lock_guard<std::mutex> l(lock);
  double at_stamp = 0.0, at_arrival = 0.0;
  int n = 0;
  for (const ReferenceSample& m : poses) {
    Eigen::Vector3d then, arrived;
    if (!truthAt(m.t, then) || !truthAt(m.t + 0.025, arrived)) continue;
    at_stamp += (m.position - then).norm();
    at_arrival += (m.position - arrived).norm();
    ++n;
  }
  ASSERT_GT(n, 100) << "mocap/pose samples over the leg";
  at_stamp /= n;
  at_arrival /= n;
  EXPECT_LT(at_stamp, 0.001) << "mean distance of mocap/pose from the truth at its stamp [m]";
  EXPECT_GT(at_arrival, 5.0 * at_stamp) << "it must be the delayed pose: mean distance from the truth 25 ms later "
                                        << at_arrival << " m";
  std::cout << "mocap/pose over a leg: " << at_stamp * 1e3 << " mm from the truth at its stamp, " << at_arrival * 1e3
            << " mm from the truth 25 ms later" << std::endl;
  ASSERT_TRUE(have_horizon) << "no estimate/horizon_markers";
  ASSERT_EQ(horizon.markers.size(), 2u);
  EXPECT_EQ(horizon.markers[0].type, visualization_msgs::Marker::ARROW);
  EXPECT_EQ(horizon.markers[0].points.size(), 2u);
  const std::string label = horizon.markers[1].text;
  const size_t at = label.find("horizon ");
  ASSERT_NE(at, std::string::npos) << label;
  const double ms = std::stod(label.substr(at + 8));
  EXPECT_GE(ms, 50.0) << label;
  EXPECT_LE(ms, 56.0) << label;
  std::cout << "horizon label: " << label << std::endl;
  // The label shows the measured latency: 25 ms uplink + 25 ms motion capture.
  const size_t lat = label.find("latency ");
  ASSERT_NE(lat, std::string::npos) << label;
  EXPECT_NEAR(std::stod(label.substr(lat + 8)), 50.0, 2.0) << label;
  EXPECT_NE(label.find("measured"), std::string::npos) << label;
}

TEST_F(Latency, C2_TheMeasuredLatencyIsTheConfiguredTotalFrom5s) {
  // estimate/latency (10 Hz of sim time) over the whole flight so far:
  // within 2 ms of the configured 50 ms from 5 s on, never missing.
  std::lock_guard<std::mutex> lock(m);
  int judged = 0, missing = 0;
  double worst = 0.0, worst_at = 0.0, worst_value = 0.0;
  for (const auto& [t, l] : latencies) {
    if (t < 5.0) continue;
    ++judged;
    if (!std::isfinite(l)) {
      ++missing;
      continue;
    }
    if (std::abs(l - 0.050) > worst) {
      worst = std::abs(l - 0.050);
      worst_at = t;
      worst_value = l;
    }
  }
  ASSERT_GT(judged, 50) << "estimate/latency samples from 5 s on";
  EXPECT_EQ(missing, 0) << "estimate/latency NaN from 5 s on";
  EXPECT_LT(worst, 0.002) << "expected 50 ms, got " << worst_value * 1e3 << " ms at t = " << worst_at << " s";
  std::cout << "estimate/latency from 5 s on: " << judged << " samples, largest |estimate - 50 ms| " << worst * 1e3
            << " ms" << std::endl;
}

TEST_F(Latency, D_Land) {
  const auto r = client->trigger("land");
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_TRUE(client->waitState("landed", 30.0)) << "expected landed, got " << client->state();
}

}  // namespace

int main(int argc, char** argv) {
  return runRosTests(argc, argv, "latency_test", [] {
    return ReportJson{{"with_max_error_m", with_predictor.max_error_m},
                      {"with_rmse_m", with_predictor.rmse_m},
                      {"without_max_error_m", without_predictor.max_error_m},
                      {"without_rmse_m", without_predictor.rmse_m}};
  });
}
