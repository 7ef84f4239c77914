// Motor/ESC loop: per-rotor thrust setpoints (from the attitude controller)
// and measured rotor speeds (from the vehicle) in, motor commands out, one
// loop per rotor in the configured mode (kestrel::EscBank). A watchdog cuts
// to the failsafe when setpoints stop arriving (realtime mode; in lockstep
// the chain cannot advance without them) and says so on ROS (esc/status).
// Telemetry on ROS.
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "kestrel/esc/esc_bank.hpp"
#include "kestrel_msgs/EscTelemetry.h"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/loop_handoff.hpp"
#include "kestrel_nodes/node_main.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/receive.hpp"
#include "kestrel_nodes/ros_convert.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"

using namespace kestrel_nodes;

namespace {

// esc/telemetry of one tick, as the loop hands it to the ROS thread.
struct TelemetrySnapshot {
  double t{0.0};
  bool armed{false}, tripped{false};
  Eigen::VectorXd thrust_setpoint, speed_setpoint, thrust_estimate, axial_velocity_estimate, speed, power, command;
};

TelemetrySnapshot sizedFor(size_t rotors) {
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rotors));
  return TelemetrySnapshot{0.0, false, false, z, z, z, z, z, z, z};
}

class EscNode {
 public:
  EscNode(ros::NodeHandle& nh, ros::NodeHandle&, const NodeSetup& s)
      : setup_(s),
        rotors_(s.chain().nominal.rotorCount()),
        bank_(s.chain().esc, s.chain().esc_thrust, s.chain().esc_bank, rotors_, s.dt()),
        bus_(s.links(), s.vehicle(), s.injected_loss, s.simulator_on_this_host),
        out_(bus_.outlet("motor_command")),
        codec_(rotors_),
        ticks_(s.lockstep(), s.dt()),
        watchdog_trips_(ticks_.timing().counter("watchdog_trips")),
        first_trip_ms_(ticks_.timing().counter("watchdog_first_trip_ms")),
        setpoints_(ticks_),
        feedback_(ticks_),
        telemetry_every_(static_cast<int>(0.02 / s.dt())),  // 50 Hz
        telemetry_(kHandoffCapacity, sizedFor(rotors_)),
        telemetry_snapshot_(sizedFor(rotors_)),
        telemetry_drawn_(sizedFor(rotors_)) {
    telemetry_pub_ = nh.advertise<kestrel_msgs::EscTelemetry>("esc/telemetry", kHandoffCapacity);
    status_pub_ = nh.advertise<std_msgs::String>("esc/status", 1, true);
    telemetry_timer_ = nh.createWallTimer(ros::WallDuration(handoffDrainPeriod(s.lockstep(), telemetry_every_ * s.dt())),
                                          [this](const ros::WallTimerEvent&) { publishTelemetry(); });
    say(std::string("ok, mode ") + kestrel::toString(s.chain().esc_bank.mode), false);
    // Tick k: the thrust setpoint and the rotor feedback of tick k.
    receive<kestrel_lcm::rotor_thrust_setpoint_t>(bus_, "rotor_thrust_setpoint", codec_, setpoints_);
    receive<kestrel_lcm::rotor_feedback_t>(bus_, "rotor_feedback", codec_, feedback_);
    ticks_.onResend([this] { out_.republish(); });
    countAllocations(ticks_, s);
    first_trip_ms_.store(-1);
    command_.command = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rotors_));
    command_.speed_setpoint = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rotors_));
    codec_.encode(TickStamp{}, command_, msg_);  // sized once: the loop's encodes reuse the storage
    // Realtime: feedback keeps coming at 1 kHz; once the newest setpoint is
    // older than the timeout, the loops run on the feedback so the failsafe acts.
    ticks_.watchdog(feedback_, s.chain().esc_bank.watchdog_timeout_s);
  }

  void run() { runTicks(bus_, ticks_, [this](int64_t k, double t) { tick(k, t); }); }
  void report(TimingReport& r) const {
    ticks_.report(r);
    bus_.report(r);
    r.counters.emplace_back("telemetry_dropped", telemetry_.dropped());
    r.watchdog = watchdog_state_.load(std::memory_order_relaxed);
  }

 private:
  // tick/t of the output: the setpoint's, or the feedback's when the
  // watchdog runs the loops without a fresh setpoint.
  void tick(int64_t k, double t) {
    const TickMessage<RotorFeedback>* fb = feedback_.forTick(k);
    if (!fb) return;  // realtime, before the first feedback
    const TickMessage<kestrel::RotorThrustSetpoint>* sp = setpoints_.forTick(k);
    const TickMessage<kestrel::RotorThrustSetpoint>& setpoint = sp ? *sp : none_;
    // No setpoint yet (the attitude controller is not up): disarmed, which
    // stops the motors; the watchdog guards a stream that has started.
    const double age = sp ? std::max(0.0, fb->t - setpoint.t) : 0.0;
    command_.command = bank_.update(setpoint.value, fb->value.speed, age, &fb->value.power);
    for (size_t i = 0; i < rotors_; ++i) command_.speed_setpoint[static_cast<Eigen::Index>(i)] = bank_.outputs()[i].speed_setpoint;
    codec_.encode(ticks_.current(), command_, msg_);
    out_.publish(msg_);
    reportWatchdog(age);
    if (sp) setpoints_started_ = true;
    watchdog_state_.store(!setpoints_started_      ? WatchdogState::kWaiting
                          : bank_.watchdogTripped() ? WatchdogState::kTripped
                                                    : WatchdogState::kArmed,
                          std::memory_order_relaxed);
    if (k % telemetry_every_ == 0) handTelemetry(setpoint.value, *fb);
  }

  void reportWatchdog(double age) {
    if (bank_.watchdogTripped() == tripped_) return;
    tripped_ = bank_.watchdogTripped();
    const kestrel::EscBankParams& p = setup_.chain().esc_bank;
    if (tripped_ && watchdog_trips_.load() == 0) first_trip_ms_.store(std::lround(setup_.dt() * 1000.0 * static_cast<double>(ticks_.current().tick)));
    if (tripped_) LoopTiming::increment(watchdog_trips_);
    if (tripped_)
      say("watchdog: no thrust setpoint for " + std::to_string(static_cast<int>(std::lround(age * 1000.0))) +
              " ms (timeout " + std::to_string(static_cast<int>(p.watchdog_timeout_s * 1000.0)) + " ms), failsafe " +
              kestrel::toString(p.failsafe) +
              (p.failsafe == kestrel::EscFailsafe::kDescend
                   ? " (the last setpoint at " + std::to_string(static_cast<int>(std::lround(p.descent_thrust_ratio * 100.0))) +
                         " %, motors off after " + std::to_string(std::lround(p.descent_s * 1000.0)) + " ms)"
                   : std::string()),
          true);
    else
      say("setpoints back, watchdog released", false);
  }

  // Loop thread: the telemetry of this tick, handed to the ROS thread.
  void handTelemetry(const kestrel::RotorThrustSetpoint& sp, const TickMessage<RotorFeedback>& fb) {
    TelemetrySnapshot& m = telemetry_snapshot_;
    m.t = fb.t;
    m.armed = sp.armed;
    m.tripped = bank_.watchdogTripped();
    m.thrust_setpoint = sp.thrust;
    m.speed_setpoint = command_.speed_setpoint;
    for (size_t i = 0; i < rotors_; ++i) {
      m.thrust_estimate[static_cast<Eigen::Index>(i)] = bank_.outputs()[i].thrust_estimate;
      m.axial_velocity_estimate[static_cast<Eigen::Index>(i)] = bank_.outputs()[i].axial_velocity_estimate;
    }
    m.speed = fb.value.speed;
    m.power = fb.value.power;
    m.command = command_.command;
    telemetry_.push(m);
  }

  // ROS thread.
  void publishTelemetry() {
    while (telemetry_.pop(telemetry_drawn_)) {
      if (telemetry_pub_.getNumSubscribers() == 0) continue;
      const TelemetrySnapshot& d = telemetry_drawn_;
      kestrel_msgs::EscTelemetry m;
      m.header.stamp = ros::Time(d.t);
      m.mode = kestrel::toString(setup_.chain().esc_bank.mode);
      m.armed = d.armed;
      m.watchdog_tripped = d.tripped;
      m.thrust_setpoint = toStd(d.thrust_setpoint);
      m.speed_setpoint = toStd(d.speed_setpoint);
      m.thrust_estimate = toStd(d.thrust_estimate);
      m.axial_velocity_estimate = toStd(d.axial_velocity_estimate);
      m.speed = toStd(d.speed);
      m.power = toStd(d.power);
      m.command = toStd(d.command);
      telemetry_pub_.publish(m);
    }
  }

  void say(const std::string& text, bool warn) {
    std_msgs::String m;
    m.data = text;
    status_pub_.publish(m);
    if (warn) ROS_WARN("esc: %s", text.c_str());
    else ROS_INFO("esc: %s", text.c_str());
  }

  const NodeSetup& setup_;
  const size_t rotors_;
  kestrel::EscBank bank_;
  LcmBus bus_;
  LcmBus::Outlet& out_;
  LcmCodec codec_;
  TickScheduler ticks_;
  std::atomic<int64_t>& watchdog_trips_;
  std::atomic<int64_t>& first_trip_ms_;  // sim time of the first trip [ms] (-1: none)
  Trigger<kestrel::RotorThrustSetpoint> setpoints_;
  Join<RotorFeedback> feedback_;
  const TickMessage<kestrel::RotorThrustSetpoint> none_{};  // no setpoint yet: disarmed
  MotorCommand command_;
  kestrel_lcm::motor_command_t msg_{};
  ros::Publisher telemetry_pub_, status_pub_;
  int telemetry_every_;
  LoopHandoff<TelemetrySnapshot> telemetry_;
  TelemetrySnapshot telemetry_snapshot_, telemetry_drawn_;
  ros::WallTimer telemetry_timer_;
  bool tripped_{false};
  bool setpoints_started_{false};  // the watchdog guards the setpoint stream once it has started
  std::atomic<WatchdogState> watchdog_state_{WatchdogState::kWaiting};  // for the diagnostics (ROS thread)
};

}  // namespace

int main(int argc, char** argv) { return nodeMain<EscNode>(argc, argv, "esc"); }
