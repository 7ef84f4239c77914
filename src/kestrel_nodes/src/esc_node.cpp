// Motor/ESC loop: per-rotor thrust setpoints (from the attitude controller)
// and measured rotor speeds (from the vehicle) in, motor commands out, one
// loop per rotor in the configured mode (kestrel::EscBank). A watchdog cuts
// to the failsafe when setpoints stop arriving (realtime mode; in lockstep
// the chain cannot advance without them) and says so on ROS (esc/status).
// Telemetry on ROS.
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <std_msgs/String.h>

#include "kestrel/esc/esc_bank.hpp"
#include "kestrel_msgs/EscTelemetry.h"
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
  kestrel::EscBank bank(setup.chain.esc, setup.chain.esc_thrust, setup.chain.esc_bank, n, setup.dt);
  LcmBus bus(setup.links, setup.vehicle);
  ros::Publisher telemetry = nh.advertise<kestrel_msgs::EscTelemetry>("esc/telemetry", 10);
  ros::Publisher status = nh.advertise<std_msgs::String>("esc/status", 1, true);
  auto say = [&](const std::string& text, bool warn) {
    std_msgs::String m;
    m.data = text;
    status.publish(m);
    if (warn) ROS_WARN("esc: %s", text.c_str());
    else ROS_INFO("esc: %s", text.c_str());
  };
  say(std::string("ok, mode ") + kestrel::toString(setup.chain.esc_bank.mode), false);
  bool tripped = false;
  int telemetry_every = static_cast<int>(0.02 / setup.dt);  // 50 Hz

  TickQueue<kestrel_lcm::rotor_thrust_setpoint_t> setpoints;
  TickQueue<kestrel_lcm::rotor_feedback_t> feedback;
  int64_t next = 0;
  kestrel_lcm::motor_command_t out{};
  bool have_out = false;

  bus.subscribe<kestrel_lcm::rotor_thrust_setpoint_t>("rotor_thrust_setpoint",
                                                      [&](const auto& m) { setpoints.put(m, next); });
  bus.subscribe<kestrel_lcm::rotor_feedback_t>("rotor_feedback", [&](const auto& m) { feedback.put(m, next); });

  // tick/t of the output: the setpoint's, or the feedback's when the watchdog
  // runs the loops without a fresh setpoint.
  // Reused every tick (no allocation in the 1 kHz loop).
  kestrel::RotorThrustSetpoint s;
  Eigen::VectorXd speeds, power;
  auto compute = [&](const kestrel_lcm::rotor_thrust_setpoint_t& sp, const kestrel_lcm::rotor_feedback_t& fb,
                     int64_t tick, double t) {
    const double age = std::max(0.0, fb.t - sp.t);
    s.armed = sp.armed;
    assign(sp.thrust, s.thrust);
    assignOrZero(fb.speed, static_cast<Eigen::Index>(n), speeds);
    assignOrZero(fb.power, static_cast<Eigen::Index>(n), power);
    const Eigen::VectorXd& cmd = bank.update(s, speeds, age, &power);
    if (bank.watchdogTripped() != tripped) {
      tripped = bank.watchdogTripped();
      if (tripped)
        say("watchdog: no thrust setpoint for " + std::to_string(static_cast<int>(std::lround(age * 1000.0))) + " ms (timeout " +
                std::to_string(static_cast<int>(setup.chain.esc_bank.watchdog_timeout_s * 1000.0)) + " ms), failsafe " +
                kestrel::toString(setup.chain.esc_bank.failsafe),
            true);
      else
        say("setpoints back, watchdog released", false);
    }
    out.tick = tick;
    out.t = t;
    out.n = static_cast<int32_t>(n);
    out.command.assign(cmd.data(), cmd.data() + cmd.size());  // keeps its capacity
    out.speed_setpoint.resize(n);
    for (size_t i = 0; i < n; ++i) out.speed_setpoint[i] = bank.outputs()[i].speed_setpoint;
    bus.publish("motor_command", out);
    have_out = true;
    if (telemetry.getNumSubscribers() > 0 && tick % telemetry_every == 0) {
      kestrel_msgs::EscTelemetry t;
      t.header.stamp = ros::Time(fb.t);
      t.mode = kestrel::toString(setup.chain.esc_bank.mode);
      t.armed = sp.armed;
      t.watchdog_tripped = bank.watchdogTripped();
      t.thrust_setpoint = sp.thrust;
      t.speed_setpoint = out.speed_setpoint;
      t.thrust_estimate.resize(n);
      t.axial_velocity_estimate.resize(n);
      for (size_t i = 0; i < n; ++i) {
        t.thrust_estimate[i] = bank.outputs()[i].thrust_estimate;
        t.axial_velocity_estimate[i] = bank.outputs()[i].axial_velocity_estimate;
      }
      t.speed = fb.speed;
      t.power = fb.power;
      t.command = out.command;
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
        compute(*sp, *fb, sp->tick, sp->t);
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
        if (fb) compute(*setpoints.at(k), *fb, k, setpoints.at(k)->t);
        next = k + 1;
        setpoints.dropBefore(next);
      }
      // Watchdog: feedback keeps coming at 1 kHz; if the newest setpoint is
      // older than the timeout, run the loops on it so the failsafe acts.
      const auto* fb = feedback.latest();
      const auto* sp = setpoints.latest();
      if (fb && (!sp || fb->t - sp->t > setup.chain.esc_bank.watchdog_timeout_s) && fb->tick >= next) {
        kestrel_lcm::rotor_thrust_setpoint_t none{};
        const kestrel_lcm::rotor_thrust_setpoint_t& last = sp ? *sp : none;
        compute(last, *fb, fb->tick, fb->t);
        next = fb->tick + 1;
      }
      feedback.dropBefore(next);
    }
  }
  return 0;
}
