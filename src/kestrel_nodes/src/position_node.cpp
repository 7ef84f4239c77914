// Position controller and flight supervisor: predicted state in, collective
// thrust and attitude setpoint out (over the uplink). Owns the ROS
// supervisory interface: takeoff / land / land_now / emergency_stop (std_srvs/Trigger),
// goto (kestrel_msgs/GoTo) and the goal topic (geometry_msgs/PoseStamped),
// status (kestrel_msgs/FlightStatus) and reference markers for rviz.
// Flies the scenario's mission when it has one, and writes its result.
#include <geometry_msgs/PoseStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>

#include "kestrel/common/so3.hpp"
#include "kestrel/position/position_loop.hpp"
#include "kestrel_msgs/FlightStatus.h"
#include "kestrel_msgs/GoTo.h"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/loop_handoff.hpp"
#include "kestrel_nodes/node_main.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/receive.hpp"
#include "kestrel_nodes/ros_callback_thread.hpp"
#include "kestrel_nodes/ros_convert.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"
#include "kestrel_nodes/trajectory_request.hpp"
#include "kestrel_nodes/visualisation.hpp"

using namespace kestrel_nodes;

namespace {

class PositionNode {
 public:
  PositionNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeSetup& s)
      : setup_(s),
        loop_(s.chain().nominal, s.chain().position, s.chain().supervisor, s.dt(),
              static_cast<int>(std::lround(1.0 / (s.chain().position_rate_hz * s.dt())))),
        bus_(s.links(), s.vehicle(), s.injected_loss),
        out_(bus_.outlet("attitude_setpoint")),
        codec_(s.chain().nominal.rotorCount()),
        ticks_(s.lockstep(), s.dt()),
        estimates_(ticks_) {
    loop_.setSetpointMode(s.chain().setpoint_mode);
    if (s.scenario.mission) {
      loop_.setMission(*s.scenario.mission);
      ROS_INFO("position_controller: flying the mission of scenario %s", s.scenario.path.c_str());
    }
    pnh.param("result_file", result_file_, std::string());
    pnh.param("exit_when_mission_ends", exit_when_mission_ends_, false);
    status_pub_ = nh.advertise<kestrel_msgs::FlightStatus>("status", kHandoffCapacity, true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("reference_markers", 2, true);
    // The commands that make the vehicle safe are served by a thread of
    // their own: a slow request on the main callback thread (a long
    // trajectory's envelope check) never keeps them waiting.
    ros::NodeHandle safety(nh);
    safety.setCallbackQueue(&safety_queue_);
    services_.push_back(safety.advertiseService("emergency_stop", &PositionNode::onEmergency, this));
    services_.push_back(safety.advertiseService("land", &PositionNode::onLand, this));
    services_.push_back(safety.advertiseService("land_now", &PositionNode::onLandNow, this));
    services_.push_back(safety.advertiseService("hold", &PositionNode::onHold, this));
    safety_thread_ = std::make_unique<RosCallbackThread>(s.callbacks, &safety_queue_);
    services_.push_back(nh.advertiseService("takeoff", &PositionNode::onTakeoff, this));
    services_.push_back(nh.advertiseService("goto", &PositionNode::onGoTo, this));
    services_.push_back(nh.advertiseService("arm", &PositionNode::onArm, this));
    services_.push_back(nh.advertiseService("disarm", &PositionNode::onDisarm, this));
    services_.push_back(nh.advertiseService("start_trajectory", &PositionNode::onStartTrajectory, this));
    goal_sub_ = nh.subscribe("goal", 10, &PositionNode::onGoal, this);
    // Tick k: the state estimate of tick k.
    receive<kestrel_lcm::state_estimate_t>(bus_, "state_estimate", codec_, estimates_);
    ticks_.onResend([this] { out_.republish(); });
    countAllocations(ticks_, s);
    status_every_ = static_cast<int>(0.1 / s.dt());  // 10 Hz
    // Every snapshot the loop handed over is published, whatever the
    // lockstep speed (a status per 0.1 s of sim time, and one per change),
    // drained every 20 ms in realtime (at most 20 ms after its tick).
    status_timer_ = nh.createWallTimer(ros::WallDuration(handoffDrainPeriod(s.lockstep(), 0.02)), [this](const ros::WallTimerEvent&) {
      StatusSnapshot snap;
      while (to_ros_.pop(snap)) publishStatus(snap);
    });
  }

  // Until the mission has ended (with ~exit_when_mission_ends) or ROS shuts down.
  void run() {
    runTicks(bus_, ticks_, [this](int64_t k, double t) { tick(k, t); }, [this] { return finished_; });
    ros::WallDuration(0.3).sleep();  // let the latched status reach subscribers
  }
  void report(TimingReport& r) const {
    ticks_.report(r);
    bus_.report(r);
    r.counters.emplace_back("status_dropped", to_ros_.dropped());
  }

 private:
  void tick(int64_t k, double t) {
    const TickMessage<kestrel::StateEstimate>* estimate = estimates_.forTick(k);
    if (!estimate) return;
    if (estimate->tick != k) {
      // Lockstep, the estimate of tick k dropped by failure injection: no
      // position control without it. The last setpoint goes out again with
      // the stamp of when it was computed, so the attitude loop sees it age
      // and flies its setpoint-loss descent after its timeout (as in
      // realtime, where no tick is computed without an estimate).
      codec_.encode(ticks_.current(), last_sp_, msg_);
      out_.publish(msg_);
      return;
    }
    const kestrel::StateEstimate& e = estimate->value;
    if (!joined_ && e.valid) {
      joined_ = true;
      // The chain was already this far into its flight: this process is a
      // restart (roslaunch respawn), not the start of the flight (the five
      // nodes start within about a second of each other).
      if (t >= kRestartAfterS) resumeInFlight(t, e);
    }
    kestrel::AttitudeSetpoint sp;
    kestrel::FlightState before, after;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      before = loop_.supervisor().state();
      const int64_t events = loop_.supervisor().envelopeEvents();
      sp = loop_.update(k, e);
      after = loop_.supervisor().state();
      // Sent by the ROS thread, which also logs what the envelope monitor did.
      if (before != after || events != loop_.supervisor().envelopeEvents() || k % status_every_ == 0)
        to_ros_.push(snapshot(t, e.position));
    }
    codec_.encode(ticks_.current(), sp, msg_);
    out_.publish(msg_);
    last_sp_ = sp;
    if (before != after) ROS_INFO("flight state: %s -> %s", kestrel::toString(before), kestrel::toString(after));
    checkMission(t, e.position);
  }

  void checkMission(double t, const Eigen::Vector3d& position) {
    const kestrel::MissionSequencer* mission = loop_.mission();
    if (!mission || mission_reported_) return;
    if (mission->status() != kestrel::MissionStatus::kCompleted && mission->status() != kestrel::MissionStatus::kFailed)
      return;
    const bool ok = mission->status() == kestrel::MissionStatus::kCompleted;
    ROS_INFO("mission %s at t = %.3f s: %s", ok ? "completed" : "failed", t, mission->message().c_str());
    if (!result_file_.empty()) {
      std::ofstream f(result_file_);
      f << (ok ? "completed" : "failed: " + mission->message()) << "\n";
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      to_ros_.push(snapshot(t, position));  // the final status (run() waits for it to go out)
    }
    mission_reported_ = true;  // once: the mission stays ended while the node flies on
    finished_ = exit_when_mission_ends_;
  }

  // What the status says at one tick (mutex_ held): plain values, so the
  // loop hands it over without allocating.
  struct StatusSnapshot {
    kestrel::FlightState state{kestrel::FlightState::kLanded};
    bool armed{false}, at_goal{false}, has_mission{false};
    kestrel::MissionStatus mission{kestrel::MissionStatus::kIdle};
    Eigen::Vector3d goal{Eigen::Vector3d::Zero()}, reference{Eigen::Vector3d::Zero()},
        position{Eigen::Vector3d::Zero()};
    double goal_yaw{0.0}, reference_time{0.0}, t{0.0};
    int64_t envelope_events{0};
    kestrel::CommandMessage envelope_event;
  };
  StatusSnapshot snapshot(double t, const Eigen::Vector3d& position) const {
    const kestrel::FlightSupervisor& sup = loop_.supervisor();
    StatusSnapshot n;
    n.state = sup.state();
    n.armed = sup.armed();
    n.at_goal = sup.atGoal();
    n.goal = sup.goal();
    n.goal_yaw = sup.goalYaw();
    n.has_mission = loop_.mission() != nullptr;
    if (n.has_mission) n.mission = loop_.mission()->status();
    n.reference = sup.reference().position;
    n.reference_time = loop_.referenceTime();
    n.t = t;
    n.position = position;
    n.envelope_events = sup.envelopeEvents();
    n.envelope_event = sup.lastEnvelopeEvent();
    return n;
  }

  void publishStatus(const StatusSnapshot& n) {
    if (n.envelope_events != envelope_events_reported_) {
      envelope_events_reported_ = n.envelope_events;
      ROS_WARN("%s (t = %.3f s)", n.envelope_event.c_str(), n.t);
      std::lock_guard<std::mutex> lock(mutex_);
      last_message_ = n.envelope_event.c_str();
    }
    kestrel_msgs::FlightStatus s;
    s.state = kestrel::toString(n.state);
    s.armed = n.armed;
    s.at_goal = n.at_goal;
    s.goal = toPoint(n.goal);
    s.goal_yaw = n.goal_yaw;
    s.mission = n.has_mission ? kestrel::toString(n.mission) : "none";
    {
      std::lock_guard<std::mutex> lock(mutex_);
      s.message = last_message_;
    }
    s.reference = toPoint(n.reference);
    s.reference_time = n.reference_time;
    s.header.stamp = ros::Time(n.t);
    s.position = toPoint(n.position);
    s.header.frame_id = "world";
    status_pub_.publish(s);
    markers_pub_.publish(referenceMarkers(s));
  }

  template <typename Flag>
  bool answer(const kestrel::CommandResult& r, Flag& success, std::string& message) {
    success = r.accepted;
    message = r.message;
    last_message_ = r.message;
    if (r.accepted) ROS_INFO("%s", r.message.c_str());
    else ROS_WARN("%s", r.message.c_str());
    return true;
  }

  bool onTakeoff(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().takeoff(0.0), res.success, res.message);
  }
  bool onLand(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().land(), res.success, res.message);
  }
  bool onLandNow(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().landNow(), res.success, res.message);
  }
  bool onEmergency(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().emergencyStop(), res.success, res.message);
  }
  bool onGoTo(kestrel_msgs::GoTo::Request& req, kestrel_msgs::GoTo::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().goTo(Eigen::Vector3d(req.position.x, req.position.y, req.position.z), req.yaw),
                  res.accepted, res.message);
  }
  bool onArm(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().arm(), res.success, res.message);
  }
  bool onDisarm(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().disarm(), res.success, res.message);
  }
  bool onHold(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().hold(), res.success, res.message);
  }
  bool onStartTrajectory(kestrel_msgs::StartTrajectory::Request& req, kestrel_msgs::StartTrajectory::Response& res) {
    std::string error;
    const auto trajectory = trajectoryFromRequest(req, error);
    // The envelope check samples the whole trajectory (every 10 ms): done
    // before the lock, so the position loop never waits for it.
    const kestrel::EnvelopeCheck verdict = trajectory ? loop_.supervisor().check(*trajectory) : kestrel::EnvelopeCheck{};
    std::lock_guard<std::mutex> lock(mutex_);
    if (!trajectory) return answer(kestrel::CommandResult{false, error}, res.accepted, res.message);
    return answer(loop_.supervisor().followTrajectory(trajectory, verdict), res.accepted, res.message);
  }
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    const auto& o = msg->pose.orientation;
    const Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
    std::string refused;
    if (msg->header.frame_id != "world")
      refused = "goal refused: frame_id must be 'world' (got '" + msg->header.frame_id + "'); goal unchanged";
    else if (std::isfinite(q.norm()) && !(q.norm() > 1e-6))
      refused = "goal refused: orientation is a zero quaternion, not a rotation; goal unchanged";
    if (!refused.empty()) {
      ROS_WARN("%s", refused.c_str());
      std::lock_guard<std::mutex> lock(mutex_);
      last_message_ = refused;
      return;
    }
    const double yaw = kestrel::yawOf(q.normalized());
    uint8_t ok;
    std::string text;
    std::lock_guard<std::mutex> lock(mutex_);
    answer(loop_.supervisor().goTo(Eigen::Vector3d(msg->pose.position.x, msg->pose.position.y, msg->pose.position.z),
                                   std::isfinite(q.norm()) ? yaw : NAN),
           ok, text);
  }

  const NodeSetup& setup_;
  kestrel::PositionLoop loop_;
  LcmBus bus_;
  LcmBus::Outlet& out_;
  LcmCodec codec_;
  kestrel_lcm::attitude_setpoint_t msg_{};
  TickScheduler ticks_;
  void resumeInFlight(double t, const kestrel::StateEstimate& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    const kestrel::CommandResult r = loop_.resumeInFlight(e);
    if (r.accepted)
      ROS_WARN("position_controller: started at t = %.2f s with the vehicle in the air (a restart): %s%s", t,
               r.message.c_str(), setup_.scenario.mission ? "; the mission is not flown again" : "");
    else
      ROS_INFO("position_controller: started at t = %.2f s: %s", t, r.message.c_str());
  }

  static constexpr double kRestartAfterS = 2.0;
  bool joined_{false};  // the first valid estimate has been seen
  Trigger<kestrel::StateEstimate> estimates_;
  kestrel::AttitudeSetpoint last_sp_;  // the last one computed (sent again while estimates are dropped)
  std::mutex mutex_;
  ros::Publisher status_pub_, markers_pub_;
  ros::CallbackQueue safety_queue_;  // before the services that use it
  std::vector<ros::ServiceServer> services_;
  ros::Subscriber goal_sub_;
  int status_every_{100};
  LoopHandoff<StatusSnapshot> to_ros_{kHandoffCapacity, StatusSnapshot{}};
  ros::WallTimer status_timer_;
  std::string last_message_;
  std::string result_file_;
  bool exit_when_mission_ends_{false};
  bool finished_{false};
  bool mission_reported_{false};
  int64_t envelope_events_reported_{0};  // ROS thread
  std::unique_ptr<RosCallbackThread> safety_thread_;  // last: stops first
};

}  // namespace

int main(int argc, char** argv) { return nodeMain<PositionNode>(argc, argv, "position_controller"); }
