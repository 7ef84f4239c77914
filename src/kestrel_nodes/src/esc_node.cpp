// Motor/ESC thrust-control loop: per-rotor thrust setpoints (from the
// attitude controller) and measured rotor speeds (from the vehicle) in,
// motor commands out, one speed loop per rotor. Telemetry on ROS.
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>

#include "kestrel/esc_bank.hpp"
#include "kestrel_lcm/motor_command_t.hpp"
#include "kestrel_lcm/rotor_feedback_t.hpp"
#include "kestrel_lcm/rotor_thrust_setpoint_t.hpp"
#include "kestrel_nodes/convert.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/tick_queue.hpp"

using namespace kestrel_nodes;

int main(int argc, char** argv) {
  ros::init(argc, argv, "esc");
  ros::NodeHandle nh;
  const NodeSetup setup = loadNodeSetup("esc");
  const size_t n = setup.chain.nominal.rotorCount();
  kestrel::EscBank bank(setup.chain.esc, n, setup.dt);
  LcmBus bus(setup.links, setup.vehicle);
  ros::Publisher telemetry = nh.advertise<std_msgs::Float64MultiArray>("esc/telemetry", 10);
  int telemetry_every = static_cast<int>(0.02 / setup.dt);  // 50 Hz

  TickQueue<kestrel_lcm::rotor_thrust_setpoint_t> setpoints;
  TickQueue<kestrel_lcm::rotor_feedback_t> feedback;
  int64_t next = 0;
  kestrel_lcm::motor_command_t out{};
  bool have_out = false;

  bus.subscribe<kestrel_lcm::rotor_thrust_setpoint_t>("rotor_thrust_setpoint",
                                                      [&](const auto& m) { setpoints.put(m, next); });
  bus.subscribe<kestrel_lcm::rotor_feedback_t>("rotor_feedback", [&](const auto& m) { feedback.put(m, next); });

  auto compute = [&](const kestrel_lcm::rotor_thrust_setpoint_t& sp, const kestrel_lcm::rotor_feedback_t& fb) {
    kestrel::RotorThrustSetpoint s;
    s.armed = sp.armed;
    s.thrust = toEigen(sp.thrust);
    Eigen::VectorXd speeds = toEigen(fb.speed);
    if (speeds.size() != static_cast<Eigen::Index>(n)) speeds = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    const Eigen::VectorXd cmd = bank.update(s, speeds);
    out.tick = sp.tick;
    out.t = sp.t;
    out.n = static_cast<int32_t>(n);
    out.command = toStd(cmd);
    out.speed_setpoint.resize(n);
    for (size_t i = 0; i < n; ++i) out.speed_setpoint[i] = bank.outputs()[i].speed_setpoint;
    bus.publish("motor_command", out);
    have_out = true;
    if (telemetry.getNumSubscribers() > 0 && sp.tick % telemetry_every == 0) {
      // Layout: per rotor [thrust setpoint, speed setpoint, measured speed, command].
      std_msgs::Float64MultiArray t;
      for (size_t i = 0; i < n; ++i) {
        t.data.push_back(s.thrust.size() == static_cast<Eigen::Index>(n) ? s.thrust[static_cast<Eigen::Index>(i)] : 0.0);
        t.data.push_back(out.speed_setpoint[i]);
        t.data.push_back(speeds[static_cast<Eigen::Index>(i)]);
        t.data.push_back(out.command[i]);
      }
      telemetry.publish(t);
    }
  };

  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (ros::ok()) {
    bus.poll(20);
    if (setup.lockstep()) {
      // Tick k needs the thrust setpoint and the rotor feedback of tick k.
      if (next == 0 && !setpoints.empty()) next = setpoints.firstTick();
      while (const auto* sp = setpoints.at(next)) {
        const auto* fb = feedback.at(next);
        if (!fb) break;
        compute(*sp, *fb);
        ++next;
        setpoints.dropBefore(next);
        feedback.dropBefore(next);
      }
      if ((setpoints.takeResendRequest() | feedback.takeResendRequest()) && have_out) bus.publish("motor_command", out);
    } else {
      // Realtime: every setpoint runs the loops once, with the newest feedback.
      while (!setpoints.empty()) {
        const int64_t k = setpoints.firstTick();
        const auto* fb = feedback.at(k) ? feedback.at(k) : feedback.latest();
        if (fb) compute(*setpoints.at(k), *fb);
        next = k + 1;
        setpoints.dropBefore(next);
      }
      feedback.dropBefore(next);
    }
  }
  return 0;
}
