// Test-side client of the flight stack's ROS interface: calls the
// supervisory services and records ground truth, rotor speeds and status,
// waiting in simulation time (with a wall-clock guard so a stuck chain
// fails the test instead of hanging it).
#pragma once
#include <gtest/gtest.h>
#include <kestrel_msgs/FlightStatus.h>
#include <kestrel_msgs/GoTo.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/Trigger.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <mutex>
#include <string>
#include <vector>

#include "kestrel/eval/step_metrics.hpp"

class FlightClient {
 public:
  explicit FlightClient(const std::string& ns = "/ardrone") : nh_(ns) {
    status_sub_ = nh_.subscribe("status", 100, &FlightClient::onStatus, this);
    odom_sub_ = nh_.subscribe("ground_truth/odometry", 1000, &FlightClient::onOdometry, this);
    rotor_sub_ = nh_.subscribe("rotor_speeds", 100, &FlightClient::onRotors, this);
  }
  // The spinner threads may be inside a callback when the client goes: shut
  // the subscriptions down first (that waits for running callbacks), before
  // the members they write are destroyed (seen once as a double free at the
  // end of the estop test).
  ~FlightClient() {
    status_sub_.shutdown();
    odom_sub_.shutdown();
    rotor_sub_.shutdown();
  }
  FlightClient(const FlightClient&) = delete;
  FlightClient& operator=(const FlightClient&) = delete;

  // Waits (sim time) until pred() holds; false after sim_timeout or 120 s wall.
  bool waitFor(const std::function<bool()>& pred, double sim_timeout) {
    const ros::WallTime wall_end = ros::WallTime::now() + ros::WallDuration(120.0);
    ros::Time start = ros::Time::now();
    while (ros::ok() && ros::WallTime::now() < wall_end) {
      if (pred()) return true;
      if (!start.isZero() && (ros::Time::now() - start).toSec() > sim_timeout) return false;
      if (start.isZero()) start = ros::Time::now();
      ros::WallDuration(0.001).sleep();
    }
    return false;
  }
  bool waitSim(double seconds) {
    ros::Time start = ros::Time::now();
    return waitFor([&] { return (ros::Time::now() - start).toSec() >= seconds; }, seconds + 1.0);
  }
  bool waitState(const std::string& state, double sim_timeout) {
    return waitFor([&] { return this->state() == state; }, sim_timeout);
  }

  // A service call, retried a few times: on a loaded machine a call right
  // after the server registered can fail at the transport level once (seen
  // in CI), which is not what these tests judge.
  template <typename Srv>
  bool callService(const std::string& name, Srv& srv) {
    ros::ServiceClient c = nh_.serviceClient<Srv>(name);
    EXPECT_TRUE(c.waitForExistence(ros::Duration(30.0))) << "service " << name << " not available";
    for (int attempt = 0; attempt < 5; ++attempt) {
      if (c.call(srv)) return true;
      ros::WallDuration(0.05).sleep();
    }
    ADD_FAILURE() << "service call " << name << " failed 5 times";
    return false;
  }

  std_srvs::Trigger::Response trigger(const std::string& name) {
    std_srvs::Trigger srv;
    callService(name, srv);
    return srv.response;
  }
  kestrel_msgs::GoTo::Response goTo(double x, double y, double z, double yaw = 0.0) {
    kestrel_msgs::GoTo srv;
    srv.request.position.x = x;
    srv.request.position.y = y;
    srv.request.position.z = z;
    srv.request.yaw = yaw;
    callService("goto", srv);
    return srv.response;
  }

  std::string state() {
    std::lock_guard<std::mutex> l(m_);
    return status_.state;
  }
  kestrel_msgs::FlightStatus status() {
    std::lock_guard<std::mutex> l(m_);
    return status_;
  }
  bool haveStatus() {
    std::lock_guard<std::mutex> l(m_);
    return have_status_;
  }
  std::vector<double> rotorSpeeds() {
    std::lock_guard<std::mutex> l(m_);
    return rotors_;
  }
  Eigen::Vector3d position() {
    std::lock_guard<std::mutex> l(m_);
    return samples_.empty() ? Eigen::Vector3d::Zero() : samples_.back().position;
  }
  // Waits until the ground truth has a sample stamped at or after t (sim
  // time). On a loaded machine the odometry can arrive well behind /clock
  // (seen in CI: 0.5 s of sim time), so "ros time is past t" does not mean
  // the truth at t is in.
  bool waitTruthPast(double t, double sim_timeout) {
    return waitFor(
        [&] {
          std::lock_guard<std::mutex> l(m_);
          return !samples_.empty() && samples_.back().t >= t;
        },
        sim_timeout);
  }
  // Ground-truth samples with t >= since.
  std::vector<kestrel::TrajectorySample> samplesSince(double since) {
    std::lock_guard<std::mutex> l(m_);
    std::vector<kestrel::TrajectorySample> out;
    for (const auto& s : samples_)
      if (s.t >= since) out.push_back(s);
    return out;
  }
  ros::NodeHandle& nh() { return nh_; }

 private:
  void onStatus(const kestrel_msgs::FlightStatus::ConstPtr& s) {
    std::lock_guard<std::mutex> l(m_);
    status_ = *s;
    have_status_ = true;
  }
  void onOdometry(const nav_msgs::Odometry::ConstPtr& o) {
    std::lock_guard<std::mutex> l(m_);
    const auto& p = o->pose.pose.position;
    samples_.push_back({o->header.stamp.toSec(), Eigen::Vector3d(p.x, p.y, p.z)});
  }
  void onRotors(const std_msgs::Float64MultiArray::ConstPtr& r) {
    std::lock_guard<std::mutex> l(m_);
    rotors_ = r->data;
  }

  ros::NodeHandle nh_;
  ros::Subscriber status_sub_, odom_sub_, rotor_sub_;
  std::mutex m_;
  kestrel_msgs::FlightStatus status_;
  bool have_status_{false};
  std::vector<kestrel::TrajectorySample> samples_;
  std::vector<double> rotors_;
};

// gtest main for a ROS test node: async spinner, all tests, then (when the
// ~report_file parameter is set) the node's figures as JSON for scripts/bench
// (nlohmann: non-finite numbers are written as null).
using ReportJson = nlohmann::ordered_json;
inline int runRosTests(int argc, char** argv, const char* node_name,
                       const std::function<ReportJson()>& report = nullptr) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node_name);
  ros::NodeHandle pnh("~");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int r = RUN_ALL_TESTS();
  std::string path;
  if (report && pnh.getParam("report_file", path) && !path.empty()) {
    std::ofstream f(path);
    f << report().dump(2) << "\n";
  }
  ros::shutdown();
  return r;
}
