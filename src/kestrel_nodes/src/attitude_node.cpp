// Onboard attitude controller: IMU in (1 kHz), attitude setpoint in over the
// radio uplink (its latency modelled as a delay line in ticks), per-rotor
// thrust setpoints out. Publishes its attitude estimate on ROS for rviz.
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>

#include "kestrel/attitude_loop.hpp"
#include "kestrel/delay_line.hpp"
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
  kestrel::AttitudeLoop loop(setup.chain.nominal, setup.chain.estimator, setup.chain.attitude, setup.dt);
  kestrel::DelayLine<kestrel::AttitudeSetpoint> uplink(
      static_cast<size_t>(std::lround(setup.chain.uplink_delay_s / setup.dt)), kestrel::AttitudeSetpoint{});
  LcmBus bus(setup.links, setup.vehicle);

  TickQueue<kestrel_lcm::imu_t> imus;
  TickQueue<kestrel_lcm::attitude_setpoint_t> setpoints;
  int64_t next = 0;
  kestrel_lcm::rotor_thrust_setpoint_t out{};
  bool have_out = false;

  bus.subscribe<kestrel_lcm::imu_t>("imu", [&](const auto& m) { imus.put(m, next); });
  bus.subscribe<kestrel_lcm::attitude_setpoint_t>("attitude_setpoint", [&](const auto& m) { setpoints.put(m, next); });

  auto compute = [&](const kestrel_lcm::imu_t& imu, const kestrel::AttitudeSetpoint& issued) {
    kestrel::ImuReading r;
    r.gyro = vec3(imu.gyro);
    r.specific_force = vec3(imu.specific_force);
    const kestrel::AttitudeSetpoint& arrived = uplink.push(issued);
    const kestrel::RotorThrustSetpoint sp = loop.update(r, arrived);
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
