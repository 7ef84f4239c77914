// Onboard attitude controller: IMU in (1 kHz), attitude setpoint in over the
// radio uplink (its latency modelled as a delay line in ticks), per-rotor
// thrust setpoints out. Publishes its attitude estimate on ROS for rviz.
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>

#include <std_msgs/String.h>

#include <atomic>

#include "kestrel/attitude/attitude_loop.hpp"
#include "kestrel_msgs/SetAttitudeLaw.h"
#include "kestrel/common/delay_line.hpp"
#include "kestrel_lcm/attitude_setpoint_t.hpp"
#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_lcm/rotor_thrust_setpoint_t.hpp"
#include "kestrel_nodes/convert.hpp"
#include "kestrel_nodes/lcm_convert.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/tick_queue.hpp"

using namespace kestrel_nodes;

int main(int argc, char** argv) {
  ros::init(argc, argv, "attitude_controller");
  ros::NodeHandle nh;
  const NodeSetup setup = loadNodeSetup("attitude_controller");
  kestrel::AttitudeLoop loop(setup.chain.nominal, setup.chain.estimator, setup.chain.attitude, setup.dt,
                            setup.chain.allocation);
  kestrel::DelayLine<kestrel::AttitudeSetpoint> uplink(
      static_cast<size_t>(std::lround(setup.chain.uplink_delay_s / setup.dt)), kestrel::AttitudeSetpoint{},
      static_cast<size_t>(std::lround(setup.chain.uplink_jitter_s / setup.dt)), setup.chain.uplink_jitter_seed);
  LcmBus bus(setup.links, setup.vehicle);

  // Law switching (ROS, supervisory): the service thread only records the
  // request; the loop applies it at the start of its next tick.
  std::atomic<int> requested(static_cast<int>(loop.law()));
  std::atomic<int> active(static_cast<int>(loop.law()));
  ros::Publisher law_topic = nh.advertise<std_msgs::String>("attitude/law", 1, true);
  auto announce = [&](kestrel::AttitudeLawType t) {
    std_msgs::String m;
    m.data = kestrel::toString(t);
    law_topic.publish(m);
  };
  announce(loop.law());
  ros::ServiceServer set_law = nh.advertiseService<kestrel_msgs::SetAttitudeLaw::Request,
                                                   kestrel_msgs::SetAttitudeLaw::Response>(
      "attitude/set_law", [&](kestrel_msgs::SetAttitudeLaw::Request& req, kestrel_msgs::SetAttitudeLaw::Response& res) {
        kestrel::AttitudeLawType t;
        if (!kestrel::parseAttitudeLaw(req.law, t)) {
          res.success = false;
          res.message = "law '" + req.law + "' is not known (expected one of " + kestrel::attitudeLawNames() + ")";
        } else {
          requested = static_cast<int>(t);
          res.success = true;
          res.message = std::string("switching to ") + kestrel::toString(t) + " at the next tick";
        }
        res.active = kestrel::toString(static_cast<kestrel::AttitudeLawType>(active.load()));
        return true;
      });

  TickQueue<kestrel_lcm::imu_t> imus;
  TickQueue<kestrel_lcm::attitude_setpoint_t> setpoints;
  int64_t next = 0;
  kestrel_lcm::rotor_thrust_setpoint_t out{};
  bool have_out = false;

  bus.subscribe<kestrel_lcm::imu_t>("imu", [&](const auto& m) { imus.put(m, next); });
  bus.subscribe<kestrel_lcm::attitude_setpoint_t>("attitude_setpoint", [&](const auto& m) { setpoints.put(m, next); });

  auto compute = [&](const kestrel_lcm::imu_t& imu, const kestrel::AttitudeSetpoint& issued) {
    if (requested != active) {
      loop.setLaw(static_cast<kestrel::AttitudeLawType>(requested.load()));
      active = static_cast<int>(loop.law());
      announce(loop.law());
      ROS_INFO("attitude_controller: law %s from tick %lld", kestrel::toString(loop.law()),
               static_cast<long long>(imu.tick));
    }
    kestrel::ImuReading r;
    r.gyro = vec3(imu.gyro);
    r.specific_force = vec3(imu.specific_force);
    const kestrel::AttitudeSetpoint& arrived = uplink.push(issued);
    kestrel::RigidBodyState truth;  // for the estimator's `truth` source only
    truth.attitude = quat(imu.truth_attitude);
    truth.angular_velocity = vec3(imu.truth_angular_velocity);
    const kestrel::RotorThrustSetpoint sp = loop.update(r, arrived, imu.t, &truth);
    out.tick = imu.tick;
    out.t = imu.t;
    out.armed = sp.armed;
    out.n = static_cast<int32_t>(sp.thrust.size());
    out.thrust = toStd(sp.thrust);
    for (int i = 0; i < 4; ++i) out.unallocated[i] = sp.unallocated[i];
    bus.publish("rotor_thrust_setpoint", out);
    have_out = true;
  };

  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (ros::ok()) {
    bus.poll(20);
    if (setup.lockstep()) {
      if (next == 0 && !imus.empty()) next = imus.firstTick();
      while (const auto* imu = imus.at(next)) {
        const auto* sp = setpoints.at(next);
        if (!sp) break;
        compute(*imu, fromLcm(*sp));
        ++next;
        imus.dropBefore(next);
        setpoints.dropBefore(next);
      }
      if ((imus.takeResendRequest() | setpoints.takeResendRequest()) && have_out)
        bus.publish("rotor_thrust_setpoint", out);
    } else {
      // Realtime: every IMU sample runs the loop once, with the newest setpoint.
      while (!imus.empty()) {
        const int64_t k = imus.firstTick();
        const auto* sp = setpoints.latest();
        compute(*imus.at(k), sp ? fromLcm(*sp) : kestrel::AttitudeSetpoint{});
        next = k + 1;
        imus.dropBefore(next);
      }
      setpoints.dropBefore(next);
    }
  }
  return 0;
}
