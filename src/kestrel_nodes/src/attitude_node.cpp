// Onboard attitude controller: IMU in (1 kHz), attitude setpoint in over the
// radio uplink (its latency modelled in ticks by kestrel::UplinkDelay),
// per-rotor thrust setpoints out (kestrel::AttitudeLoop), with the echo of the
// setpoint each tick flies (its issue stamp: the telemetry the predictor
// measures the uplink delay from, kestrel::UplinkDelay::echo). The attitude law
// is switchable in flight (attitude/set_law) and announced on attitude/law.
//
// Tick k pushes the setpoint issued at tick k - d (d: the uplink delay in
// ticks) into the modelled uplink, which holds the remaining jitter: the
// same arrivals as the in-process chain's, without waiting for the position
// controller's output of tick k. In realtime a setpoint that is not here
// when IMU k is computed is late: the newest earlier one stands in, and it
// is counted (late_attitude_setpoint); the age of the setpoint each tick
// flies is measured (setpoint_age_ticks).
//
// The rotor feedback of tick k (the ESCs' measured rotor speeds, on the
// simulator's rotor_feedback channel, as the ESC node reads them) goes to the
// loop for the incremental law's achieved torque (indi.actuator
// rotor_speed), as the in-process chain hands it over.
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <array>
#include <atomic>
#include <cmath>

#include "kestrel/attitude/attitude_loop.hpp"
#include "kestrel/links/link_ticks.hpp"
#include "kestrel/links/uplink_delay.hpp"
#include "kestrel_msgs/SetAttitudeLaw.h"
#include "kestrel_nodes/AttitudeConfig.h"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/live_tuning.hpp"
#include "kestrel_nodes/loop_handoff.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/node_main.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/receive.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"

using namespace kestrel_nodes;

namespace {

class AttitudeNode {
 public:
  AttitudeNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeSetup& s)
      : setup_(s),
        loop_(s.chain().nominal, s.chain().estimator, s.chain().attitude, s.dt(), s.chain().allocation),
        uplink_(s.chain().uplink_delay_s, s.chain().uplink_jitter_s, s.chain().uplink_jitter_seed, s.dt(),
                static_cast<size_t>(kestrel::linkTicks(s.chain().uplink_delay_s, s.dt()))),
        bus_(s.links(), s.vehicle(), s.injected_loss, s.simulator_on_this_host),
        out_(bus_.outlet("rotor_thrust_setpoint")),
        codec_(s.chain().nominal.rotorCount()),
        ticks_(s.lockstep(), s.dt()),
        imus_(ticks_),
        setpoints_(ticks_, static_cast<int64_t>(uplink_.lagTicks())),
        feedback_(ticks_),
        setpoint_age_(ticks_.timing().histogram("setpoint_age_ticks", 1.0, 4000)),
        uplink_silent_ticks_(ticks_.timing().counter("uplink_silent_ticks")),
        setpoint_loss_(ticks_.timing().counter("setpoint_loss")),
        dt_(s.dt()),
        requested_(static_cast<int>(loop_.law())),
        active_(static_cast<int>(loop_.law())) {
    law_pub_ = nh.advertise<std_msgs::String>("attitude/law", 1, true);
    announceLaw();
    set_law_ = nh.advertiseService("attitude/set_law", &AttitudeNode::onSetLaw, this);
    // Tick k: the IMU sample of tick k and the attitude setpoint of tick k - d.
    receive<kestrel_lcm::imu_t>(bus_, "imu", codec_, imus_);
    receive<kestrel_lcm::attitude_setpoint_t>(bus_, "attitude_setpoint", codec_, setpoints_);
    receive<kestrel_lcm::rotor_feedback_t>(bus_, "rotor_feedback", codec_, feedback_);
    ticks_.onResend([this] { out_.republish(); });
    countAllocations(ticks_, s);
    // The first message encoded at start-up, so the loop's encodes reuse its storage.
    out_value_.thrust.setZero(static_cast<Eigen::Index>(s.chain().nominal.rotorCount()));
    codec_.encode(TickStamp{}, out_value_, msg_);
    // Live tuning of every law's gains (dynamic_reconfigure on ~,
    // live_tuning.hpp): checked on the ROS thread, applied at the next tick.
    live_ = std::make_unique<LiveTuning<kestrel_nodes::AttitudeConfig, kestrel::AttitudeLawParams>>(
        pnh, "attitude_controller", "attitude", kestrel::AttitudeLawParams::tunableFields(), s.chain().attitude,
        [](const kestrel::AttitudeLawParams&, kestrel::AttitudeLawParams& p, kestrel::ParamCheck& c) { p.validate(c); },
        [this](const kestrel::AttitudeLawParams& p) { return tuning_.push(p); });
  }

  void run() { runTicks(bus_, ticks_, [this](int64_t k, double t) { tick(k, t); }); }
  void report(TimingReport& r) const {
    ticks_.report(r);
    bus_.report(r);
    r.watchdog = watchdog_state_.load(std::memory_order_relaxed);
  }

 private:
  void tick(int64_t k, double t) {
    applyRequestedLaw(k);
    // Live tuning: the newest accepted gains, from this tick (the law keeps its state).
    bool tuned = false;
    while (tuning_.pop(tuned_)) tuned = true;
    if (tuned) loop_.retune(tuned_);
    // (Dropped by failure injection, lockstep: the newest before it, held.)
    const TickMessage<ImuMessage>* sample = imus_.forTick(k);
    if (!sample) return;
    const ImuMessage& imu = sample->value;
    if (first_tick_ < 0) first_tick_ = k;
    // Before the first d ticks have passed no setpoint can have been issued d ticks ago.
    const bool issued_yet = k - first_tick_ >= static_cast<int64_t>(uplink_.lagTicks());
    const TickMessage<kestrel::AttitudeSetpoint>* issued = setpoints_.forTick(k);
    const kestrel::AttitudeSetpoint& arrived =
        issued_yet ? uplink_.push(issued ? issued->value : none_) : uplink_.hold();
    if (issued && arrived.stamp > 0.0) recordAge(setpoints_.at(k - setpoints_.lag()) != nullptr, std::round((t - arrived.stamp) / dt_));
    // (Missing, which only failure injection or realtime lateness does: the newest before, or the model.)
    const TickMessage<RotorFeedback>* fb = feedback_.forTick(k);
    out_value_ = loop_.update(imu.reading, arrived, t, &imu.truth, fb ? &fb->value.speed : nullptr);  // (same length: no allocation)
    // The watchdog: the setpoint-loss failsafe, guarding the uplink once a setpoint has come over it.
    if (arrived.stamp > 0.0) setpoints_started_ = true;
    watchdog_state_.store(!setpoints_started_                ? WatchdogState::kWaiting
                          : loop_.setpointLoss().active() ? WatchdogState::kTripped
                                                          : WatchdogState::kArmed,
                          std::memory_order_relaxed);
    out_value_.echo = uplink_.echo(t);  // telemetry: the stamp of the setpoint this tick flies
    codec_.encode(ticks_.current(), out_value_, msg_);
    out_.publish(msg_);
    // Rare (a lost uplink), so said from the loop, once per loss.
    if (loop_.setpointLoss().activations() > setpoint_loss_.load(std::memory_order_relaxed)) {
      LoopTiming::increment(setpoint_loss_);
      const kestrel::SetpointLossParams& p = setup_.chain().attitude.setpoint_loss;
      ROS_WARN("attitude_controller: no attitude setpoint for %.0f ms at t = %.3f s: level, descending at %.2f m/s, "
               "motors off after %.1f s unless setpoints return",
               p.timeout_s * 1e3, t, p.descent_rate, p.motors_off_s);
    }
  }

  // The age measures the uplink while it runs. Ticks flown while the due
  // setpoint is missing wait here until the uplink delivers again (then they
  // count, late); a gap longer than kSilentTicks is a silent uplink (the
  // position controller gone, e.g. after the mission), counted apart.
  void recordAge(bool due_here, double age) {
    if (due_here) {
      for (int i = 0; i < pending_; ++i) setpoint_age_.add(pending_ages_[static_cast<size_t>(i)]);
      pending_ = 0;
      silent_ = false;
      setpoint_age_.add(age);
    } else if (silent_) {
      LoopTiming::increment(uplink_silent_ticks_);
    } else if (pending_ < static_cast<int>(pending_ages_.size())) {
      pending_ages_[static_cast<size_t>(pending_++)] = age;
    } else {
      LoopTiming::increment(uplink_silent_ticks_, pending_ + 1);
      pending_ = 0;
      silent_ = true;
    }
  }

  // Law switching (ROS, supervisory): the service thread only records the
  // request; the loop applies it at the start of its next tick.
  bool onSetLaw(kestrel_msgs::SetAttitudeLaw::Request& req, kestrel_msgs::SetAttitudeLaw::Response& res) {
    kestrel::AttitudeLawType t = kestrel::AttitudeLawType::kQuaternionPd;
    if (!kestrel::parseAttitudeLaw(req.law, t)) {
      res.success = false;
      res.message = "law '" + req.law + "' is not known (expected one of " + kestrel::attitudeLawNames() + ")";
    } else {
      requested_ = static_cast<int>(t);
      res.success = true;
      res.message = std::string("switching to ") + kestrel::toString(t) + " at the next tick";
    }
    // The law flying after the call (the srv's promise): the new one once accepted.
    res.active = kestrel::toString(res.success ? t : static_cast<kestrel::AttitudeLawType>(active_.load()));
    return true;
  }

  void applyRequestedLaw(int64_t k) {
    if (requested_ == active_) return;
    loop_.setLaw(static_cast<kestrel::AttitudeLawType>(requested_.load()));
    active_ = static_cast<int>(loop_.law());
    announceLaw();
    ROS_INFO("attitude_controller: law %s from tick %lld", kestrel::toString(loop_.law()), static_cast<long long>(k));
  }

  void announceLaw() {
    std_msgs::String m;
    m.data = kestrel::toString(loop_.law());
    law_pub_.publish(m);
  }

  const NodeSetup& setup_;
  kestrel::AttitudeLoop loop_;
  kestrel::UplinkDelay uplink_;
  LcmBus bus_;
  LcmBus::Outlet& out_;
  LcmCodec codec_;
  TickScheduler ticks_;
  Trigger<ImuMessage> imus_;
  Join<kestrel::AttitudeSetpoint> setpoints_;
  Join<RotorFeedback> feedback_;  // tick k's measured rotor speeds
  Histogram& setpoint_age_;  // ticks from issue to the tick that flies it
  std::atomic<int64_t>& uplink_silent_ticks_;
  std::atomic<int64_t>& setpoint_loss_;  // times the loop flew its setpoint-loss fallback
  std::array<double, TickScheduler::kSilentTicks> pending_ages_{};
  int pending_{0};
  bool silent_{false};
  bool setpoints_started_{false};
  std::atomic<WatchdogState> watchdog_state_{WatchdogState::kWaiting};  // for the diagnostics (ROS thread)
  double dt_;
  int64_t first_tick_{-1};
  const kestrel::AttitudeSetpoint none_{};
  kestrel::RotorThrustSetpoint out_value_;
  kestrel_lcm::rotor_thrust_setpoint_t msg_{};
  std::atomic<int> requested_, active_;
  ros::Publisher law_pub_;
  ros::ServiceServer set_law_;
  LoopHandoff<kestrel::AttitudeLawParams> tuning_{8, setup_.chain().attitude};
  kestrel::AttitudeLawParams tuned_{setup_.chain().attitude};
  std::unique_ptr<LiveTuning<kestrel_nodes::AttitudeConfig, kestrel::AttitudeLawParams>> live_;
};

}  // namespace

int main(int argc, char** argv) { return nodeMain<AttitudeNode>(argc, argv, "attitude_controller"); }
