// Latency-compensating predictor: delayed motion-capture poses and the
// history of issued commands in, the state predicted to the moment the next
// command acts on the vehicle out. Draws the estimate, the delayed
// measurement and the prediction horizon (an arrow from the newest delayed
// measurement to the state predicted for now + uplink, with its length in
// time and the latency estimate) on ROS.
#include <cmath>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <std_msgs/Float64.h>
#include <std_srvs/SetBool.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <atomic>
#include <cstdio>

#include "kestrel/predictor/predictor_loop.hpp"
#include "kestrel_lcm/attitude_setpoint_t.hpp"
#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_lcm/mocap_t.hpp"
#include "kestrel_lcm/state_estimate_t.hpp"
#include "kestrel_nodes/convert.hpp"
#include "kestrel_nodes/lcm_convert.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/tick_queue.hpp"

using namespace kestrel_nodes;

int main(int argc, char** argv) {
  ros::init(argc, argv, "predictor");
  ros::NodeHandle nh;
  const NodeSetup setup = loadNodeSetup("predictor");
  kestrel::PredictorLoop loop(setup.chain.predictor);
  LcmBus bus(setup.links, setup.vehicle);
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("estimate/odometry", 10);
  ros::Publisher meas_pub = nh.advertise<geometry_msgs::PoseStamped>("mocap/pose", 10);
  // Online total-latency estimate [s] (command issue -> its measured
  // effect), NaN while there is none; compare with the links' configuration.
  ros::Publisher latency_pub = nh.advertise<std_msgs::Float64>("estimate/latency", 1);
  ros::Publisher horizon_pub = nh.advertise<visualization_msgs::MarkerArray>("estimate/horizon_markers", 2);
  // Compensation on/off in flight (supervisory, ROS): the service thread
  // records the request, the loop applies it at the start of its next tick.
  std::atomic<int> compensate_request(-1);
  ros::ServiceServer compensation_srv = nh.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
      "predictor/set_compensation", [&](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
        compensate_request = req.data ? 1 : 0;
        res.success = true;
        res.message = req.data ? "latency compensation on from the next tick" : "latency compensation off from the next tick";
        ROS_INFO("predictor: %s", res.message.c_str());
        return true;
      });
  tf2_ros::TransformBroadcaster tf;
  std::optional<kestrel::PoseMeasurement> newest;  // the newest delayed measurement (by time stamp)
  const int viz_every = static_cast<int>(0.02 / setup.dt);  // 50 Hz

  TickQueue<kestrel_lcm::mocap_t> mocaps;
  TickQueue<kestrel_lcm::attitude_setpoint_t> commands;
  int64_t next = 0;
  int64_t commands_added_until = -1;
  kestrel_lcm::state_estimate_t out{};
  bool have_out = false;
  kestrel::PredictorStatus last_status = kestrel::PredictorStatus::kNoMeasurement;

  bus.subscribe<kestrel_lcm::mocap_t>("mocap", [&](const auto& m) { mocaps.put(m, next); });
  // The onboard IMU as telemetry (predictor.imu_telemetry): the sample of
  // tick j is fed at tick j + telemetry delay, in sim time, as the batch
  // runner does.
  const bool imu_telemetry = setup.chain.predictor.imu_telemetry;
  const int64_t telemetry_ticks = std::llround(setup.chain.telemetry_delay_s / setup.dt);
  TickQueue<kestrel_lcm::imu_t> imus;
  int64_t imu_fed_until = -1;
  if (imu_telemetry) bus.subscribe<kestrel_lcm::imu_t>("imu", [&](const auto& m) { imus.put(m, imu_fed_until + 1); });
  // Feeds every telemetered sample up to tick `due`; false (lockstep) when
  // the sample of `due` has not come yet.
  auto feedImu = [&](int64_t due, bool must_have) {
    if (!imu_telemetry || due < 0 || due <= imu_fed_until) return true;
    if (must_have && !imus.at(due) && (imus.empty() || imus.firstTick() <= due)) return false;
    while (!imus.empty() && imus.firstTick() <= due) {
      const kestrel_lcm::imu_t& u = *imus.at(imus.firstTick());
      loop.addImu(kestrel::ImuSample{u.t, vec3(u.gyro), vec3(u.specific_force)});
      imu_fed_until = u.tick;
      imus.dropBefore(u.tick + 1);
    }
    imu_fed_until = std::max(imu_fed_until, due);
    imus.takeResendRequest();
    return true;
  };
  bus.subscribe<kestrel_lcm::attitude_setpoint_t>("attitude_setpoint", [&](const auto& m) {
    commands.put(m, commands_added_until + 1);
  });

  auto addCommand = [&](const kestrel_lcm::attitude_setpoint_t& c) {
    loop.addCommand(fromLcm(c));
    commands_added_until = c.tick;
  };

  auto compute = [&](const kestrel_lcm::mocap_t& m) {
    const int request = compensate_request.exchange(-1);
    if (request >= 0) loop.setCompensate(request == 1);
    std::optional<kestrel::PoseMeasurement> meas;
    if (m.has_measurement) meas = kestrel::PoseMeasurement{m.stamp, vec3(m.position), quat(m.attitude)};
    const kestrel::StateEstimate e = loop.update(m.t, meas);
    if (meas && (!newest || meas->stamp > newest->stamp)) newest = meas;
    if (loop.lastStatus() != last_status) {
      if (loop.lastStatus() == kestrel::PredictorStatus::kHorizonExceeded)
        ROS_ERROR("predictor: %s (%.3f s > predictor.max_horizon_s)", kestrel::toString(loop.lastStatus()), e.horizon);
      last_status = loop.lastStatus();
    }
    out = toLcm(m.tick, m.t, e);
    bus.publish("state_estimate", out);
    have_out = true;
    if (m.tick % viz_every == 0 && e.valid) {
      const std::string frame = setup.vehicle + "/base_link_est";
      odom_pub.publish(toOdometry(m.t, frame, e.position, e.velocity, e.attitude, Eigen::Vector3d::Zero()));
      tf.sendTransform(toTransform(m.t, frame, e.position, e.attitude));
      if (newest && horizon_pub.getNumSubscribers() > 0) {
        visualization_msgs::MarkerArray a;
        visualization_msgs::Marker arrow;
        arrow.header.stamp = ros::Time(m.t);
        arrow.header.frame_id = "world";
        arrow.ns = "prediction_horizon";
        arrow.id = 0;
        arrow.type = visualization_msgs::Marker::ARROW;
        arrow.action = visualization_msgs::Marker::ADD;
        arrow.pose.orientation.w = 1.0;
        arrow.points.resize(2);
        arrow.points[0] = toPose(newest->position, newest->attitude).position;
        arrow.points[1] = toPose(e.position, e.attitude).position;
        arrow.scale.x = 0.01;  // shaft diameter
        arrow.scale.y = 0.02;
        arrow.scale.z = 0.02;
        arrow.color.r = 1.0f;
        arrow.color.g = 0.6f;
        arrow.color.a = 1.0f;
        visualization_msgs::Marker label = arrow;
        label.id = 1;
        label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
        label.points.clear();
        label.pose.position = arrow.points[1];
        label.pose.position.z += 0.15;
        label.scale.z = 0.06;
        double latency = 0.0;
        char text[96];
        if (loop.latencyEstimate(latency))
          std::snprintf(text, sizeof(text), "horizon %.0f ms, latency est. %.1f ms", 1e3 * e.horizon, 1e3 * latency);
        else
          std::snprintf(text, sizeof(text), "horizon %.0f ms", 1e3 * e.horizon);
        label.text = text;
        a.markers = {arrow, label};
        horizon_pub.publish(a);
      }
    }
    if (m.tick % 100 == 0) {
      std_msgs::Float64 l;
      if (!loop.latencyEstimate(l.data)) l.data = std::nan("");
      latency_pub.publish(l);
    }
    if (meas && meas_pub.getNumSubscribers() > 0) {
      geometry_msgs::PoseStamped p;
      p.header.stamp = ros::Time(meas->stamp);
      p.header.frame_id = "world";
      p.pose = toPose(meas->position, meas->attitude);
      meas_pub.publish(p);
    }
  };

  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (ros::ok()) {
    bus.poll(20);
    if (setup.lockstep()) {
      // Tick k fuses mocap(k) after every command up to tick k-1 is known.
      if (next == 0 && !mocaps.empty()) next = mocaps.firstTick();
      while (const auto* m = mocaps.at(next)) {
        while (!commands.empty() && commands.firstTick() <= next - 1) {
          addCommand(*commands.at(commands.firstTick()));
          commands.dropBefore(commands_added_until + 1);
        }
        if (next > 0 && commands_added_until < next - 1) break;
        if (!feedImu(next - telemetry_ticks, true)) break;
        compute(*m);
        ++next;
        mocaps.dropBefore(next);
      }
      commands.takeResendRequest();
      if (mocaps.takeResendRequest() && have_out) bus.publish("state_estimate", out);
    } else {
      while (!commands.empty()) {
        addCommand(*commands.at(commands.firstTick()));
        commands.dropBefore(commands_added_until + 1);
      }
      while (!mocaps.empty()) {
        const int64_t k = mocaps.firstTick();
        feedImu(k - telemetry_ticks, false);
        compute(*mocaps.at(k));
        next = k + 1;
        mocaps.dropBefore(next);
      }
    }
  }
  return 0;
}
