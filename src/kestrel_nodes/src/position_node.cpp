// Position controller and flight supervisor: predicted state in, collective
// thrust and attitude setpoint out (over the uplink). Owns the ROS
// supervisory interface: takeoff / land / land_now / emergency_stop (std_srvs/Trigger),
// takeoff_to (kestrel_msgs/Takeoff), goto (kestrel_msgs/GoTo), the goal and
// command/pose topics (geometry_msgs/PoseStamped), command/trajectory
// (trajectory_msgs/MultiDOFJointTrajectory), cmd_vel (geometry_msgs/Twist),
// rviz's 2D Nav Goal (move_base_simple/goal), the fly action
// (kestrel_msgs/Fly), status (kestrel_msgs/FlightStatus) and reference
// markers for rviz. Flies the scenario's mission when it has one, and writes
// its result.
//
// Threads: the 1 kHz loop (main thread) only ticks the position loop and
// pushes status snapshots into a LoopHandoff ring. Commands come on the ROS
// callback thread (services, topics, the action's goal and cancel) and take
// the short commands' lock around the supervisor call only (a trajectory's
// envelope check runs before it); the action's feedback and result are
// made from the snapshots the ROS thread drains, never on the loop.
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include <array>
#include <atomic>
#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>

#include "kestrel/common/so3.hpp"
#include "kestrel/position/position_loop.hpp"
#include "kestrel/trajectory/hermite_trajectory.hpp"
#include "kestrel/trajectory/polynomial_trajectories.hpp"
#include "kestrel_msgs/FlightStatus.h"
#include "kestrel_msgs/FlyAction.h"
#include "kestrel_msgs/GoTo.h"
#include "kestrel_msgs/Takeoff.h"
#include "kestrel_nodes/PositionConfig.h"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/live_tuning.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/loop_handoff.hpp"
#include "kestrel_nodes/node_main.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/receive.hpp"
#include "kestrel_nodes/ros_callback_thread.hpp"
#include "kestrel_nodes/ros_convert.hpp"
#include "kestrel_nodes/ros_inputs.hpp"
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
        bus_(s.links(), s.vehicle(), s.injected_loss, s.simulator_on_this_host),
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
    services_.push_back(nh.advertiseService("takeoff_to", &PositionNode::onTakeoffTo, this));
    services_.push_back(nh.advertiseService("goto", &PositionNode::onGoTo, this));
    services_.push_back(nh.advertiseService("arm", &PositionNode::onArm, this));
    services_.push_back(nh.advertiseService("disarm", &PositionNode::onDisarm, this));
    services_.push_back(nh.advertiseService("start_trajectory", &PositionNode::onStartTrajectory, this));
    goal_sub_ = nh.subscribe("goal", 10, &PositionNode::onGoal, this);
    subs_.push_back(nh.subscribe("command/pose", 10, &PositionNode::onCommandPose, this));
    subs_.push_back(nh.subscribe("command/trajectory", 10, &PositionNode::onCommandTrajectory, this));
    subs_.push_back(nh.subscribe("cmd_vel", 10, &PositionNode::onCmdVel, this));
    subs_.push_back(nh.subscribe("move_base_simple/goal", 10, &PositionNode::onNavGoal, this));
    // A fleet (docs/swarm.md): the other vehicles' targets from their
    // status, so that the supervisor keeps this one's apart.
    peer_names_ = loadPeerNames(pnh, "position_controller");
    peer_targets_.resize(peer_names_.size());
    for (size_t i = 0; i < peer_names_.size(); ++i)
      subs_.push_back(nh.subscribe<kestrel_msgs::FlightStatus>(
          "/" + peer_names_[i] + "/status", 10,
          [this, i](const kestrel_msgs::FlightStatus::ConstPtr& m) { onPeerStatus(i, *m); }));
    // The fly action: goal and cancel callbacks on the ROS callback thread
    // (no execute thread); feedback and the result from the status snapshots.
    fly_server_ = std::make_unique<FlyServer>(nh, "fly", false);
    fly_server_->registerGoalCallback([this] { onFlyGoal(); });
    fly_server_->registerPreemptCallback([this] { onFlyPreempt(); });
    fly_server_->start();
    // Tick k: the state estimate of tick k.
    receive<kestrel_lcm::state_estimate_t>(bus_, "state_estimate", codec_, estimates_);
    ticks_.onResend([this] { out_.republish(); });
    countAllocations(ticks_, s);
    status_every_ = static_cast<int>(0.1 / s.dt());  // 10 Hz
    // Live tuning (dynamic_reconfigure on ~, live_tuning.hpp): checked on
    // the ROS thread, applied by the loop at its next tick.
    live_ = std::make_unique<LiveTuning<kestrel_nodes::PositionConfig, kestrel::PdPositionParams>>(
        pnh, "position_controller", "position", kestrel::PdPositionParams::tunableFields(), s.chain().position,
        [](const kestrel::PdPositionParams&, kestrel::PdPositionParams& p, kestrel::ParamCheck& c) { p.validate(c); },
        [this](const kestrel::PdPositionParams& p) { return tuning_.push(p); });
    // Every snapshot the loop handed over is published, whatever the
    // lockstep speed (a status per 0.1 s of sim time, and one per change),
    // drained every 20 ms in realtime (at most 20 ms after its tick).
    status_timer_ = nh.createWallTimer(ros::WallDuration(handoffDrainPeriod(s.lockstep(), 0.02)), [this](const ros::WallTimerEvent&) {
      StatusSnapshot snap;
      while (to_ros_.pop(snap)) {
        last_position_ = snap.position;
        publishStatus(snap);
        updateFly(snap);
      }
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
    // Live tuning: the newest accepted gains, from this tick (the law's
    // integral and the disturbance filter keep their state).
    bool tuned = false;
    while (tuning_.pop(tuned_)) tuned = true;
    if (tuned) loop_.retune(tuned_);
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
    bool velocity_mode{false};
    const kestrel::Trajectory* trajectory{nullptr};  // identity only (never dereferenced on the ROS side)
    double trajectory_start{-1.0};
    // The plan ahead, for rviz: the trajectory in progress sampled every
    // kAheadStep over kAheadPoints steps from the reference time, or else
    // (go-to, hold, takeoff, landing: the reference steps to the goal, the
    // controller flies there) the line from the predicted position to the
    // goal; none in velocity mode (no plan to show) or on the ground.
    static constexpr int kAheadPoints = 31;
    static constexpr double kAheadStep = 0.1;  // [s]: 3 s ahead
    std::array<Eigen::Vector3d, kAheadPoints> ahead{};
    int ahead_count{0};
    uint64_t commands{0};  // commands accepted up to this tick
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
    n.velocity_mode = sup.velocityMode();
    n.trajectory = sup.trajectory();
    n.trajectory_start = sup.trajectoryStart();
    kestrel::FlatReference r;
    if (n.trajectory && sup.trajectoryAt(n.reference_time, r)) {
      for (int i = 0; i < StatusSnapshot::kAheadPoints; ++i)
        if (sup.trajectoryAt(n.reference_time + i * StatusSnapshot::kAheadStep, r)) n.ahead[n.ahead_count++] = r.position;
    } else if (!n.velocity_mode && n.armed && n.state != kestrel::FlightState::kArmed) {
      n.ahead[n.ahead_count++] = n.position;
      n.ahead[n.ahead_count++] = n.goal;
    }
    n.commands = commands_;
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
    s.velocity_mode = n.velocity_mode;
    s.trajectory_time = !n.trajectory ? -1.0 : n.trajectory_start < 0.0 ? 0.0 : n.reference_time - n.trajectory_start;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      s.refused = refused_;
    }
    status_pub_.publish(s);
    markers_pub_.publish(referenceMarkers(s, std::vector<Eigen::Vector3d>(n.ahead.begin(), n.ahead.begin() + n.ahead_count)));
  }

  // A command's answer (mutex_ held): counted (accepted: commands_,
  // refused: refused_), logged, the status message.
  template <typename Flag>
  bool answer(const kestrel::CommandResult& r, Flag& success, std::string& message) {
    success = r.accepted;
    message = r.message;
    last_message_ = r.message;
    if (r.accepted) {
      ++commands_;
      ROS_INFO("%s", r.message.c_str());
    } else {
      ++refused_;
      ROS_WARN("%s", r.message.c_str());
    }
    return true;
  }
  void answer(const kestrel::CommandResult& r) {
    uint8_t ok;
    std::string text;
    answer(r, ok, text);
  }
  // Peer i's target: its goal while it flies or takes off, where it is
  // otherwise (landed, landing: it occupies that place).
  void onPeerStatus(size_t i, const kestrel_msgs::FlightStatus& m) {
    const bool going = m.state == "flying" || m.state == "taking_off";
    const geometry_msgs::Point& p = going ? m.goal : m.position;
    const Eigen::Vector3d target(p.x, p.y, p.z);
    if (!target.allFinite()) return;  // a peer's status is another process's: never trusted blindly
    // Peer statuses arrive on the ROS thread alone: the list is built
    // without the loop's lock, which is held only for the hand-over.
    peer_targets_[i] = kestrel::OtherVehicleTarget{peer_names_[i], target};
    heard_.clear();
    for (const auto& t : peer_targets_)
      if (t) heard_.push_back(*t);
    std::lock_guard<std::mutex> lock(mutex_);
    loop_.supervisor().setOtherTargets(heard_);
  }

  // An input refused before it reaches the supervisor (mutex_ not held).
  void refuseInput(const std::string& why) {
    ROS_WARN("%s", why.c_str());
    std::lock_guard<std::mutex> lock(mutex_);
    ++refused_;
    last_message_ = why;
  }

  bool onTakeoff(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().takeoff(0.0), res.success, res.message);
  }
  bool onTakeoffTo(kestrel_msgs::Takeoff::Request& req, kestrel_msgs::Takeoff::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(loop_.supervisor().takeoffTo(req.height, req.duration), res.success, res.message);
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
      refuseInput(refused);
      return;
    }
    const double yaw = kestrel::yawOf(q.normalized());
    std::lock_guard<std::mutex> lock(mutex_);
    answer(loop_.supervisor().goTo(Eigen::Vector3d(msg->pose.position.x, msg->pose.position.y, msg->pose.position.z),
                                   std::isfinite(q.norm()) ? yaw : NAN));
  }

  // command/pose: a go-to, frame 'world', yaw from a unit quaternion.
  void onCommandPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    kestrel::ParamCheck chk;
    double yaw = 0.0;
    checkFrame(msg->header.frame_id, chk);
    yawOfUnit(msg->pose.orientation, "pose.orientation", yaw, chk);
    if (!chk.ok()) return refuseInput("command/pose refused: " + chk.summary() + "; goal unchanged");
    const auto& p = msg->pose.position;
    std::lock_guard<std::mutex> lock(mutex_);
    answer(loop_.supervisor().goTo(Eigen::Vector3d(p.x, p.y, p.z), yaw));
  }

  // rviz's 2D Nav Goal: x, y and the arrow's heading; the height stays the
  // current goal's (the tool puts the arrow on the ground, z = 0).
  void onNavGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    kestrel::ParamCheck chk;
    double yaw = 0.0;
    checkFrame(msg->header.frame_id, chk);
    yawOfUnit(msg->pose.orientation, "pose.orientation", yaw, chk);
    if (!chk.ok()) return refuseInput("move_base_simple/goal refused: " + chk.summary() + "; goal unchanged");
    std::lock_guard<std::mutex> lock(mutex_);
    answer(loop_.supervisor().goToAtGoalHeight(msg->pose.position.x, msg->pose.position.y, yaw));
  }

  // cmd_vel: velocity mode (frame supervisor.cmd_vel_frame); accepted
  // commands are not logged one by one (they come at 10-50 Hz), refusals
  // at most once a second (all of them counted).
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
    const Eigen::Vector3d v(msg->linear.x, msg->linear.y, msg->linear.z);
    std::lock_guard<std::mutex> lock(mutex_);
    const bool was = loop_.supervisor().velocityMode();
    const kestrel::CommandResult r = loop_.supervisor().velocity(v, msg->angular.z);
    if (!r.accepted) {
      ++refused_;
      last_message_ = r.message.c_str();
      ROS_WARN_THROTTLE(1.0, "%s", r.message.c_str());
      return;
    }
    ++commands_;
    if (!was || last_message_ != r.message.c_str()) {
      last_message_ = r.message.c_str();
      ROS_INFO("%s", r.message.c_str());
    }
  }

  // A point list or a go-to as a plan the supervisor checks and follows
  // (null with `error` when refused at the door). The plan starts where the
  // supervisor's plan is now (planStart, read under the lock).
  std::shared_ptr<const kestrel::Trajectory> planThroughPoints(const trajectory_msgs::MultiDOFJointTrajectory& msg,
                                                               const char* what, std::string& error,
                                                               std::optional<kestrel::TimedPoint>& single) {
    kestrel::ParamCheck chk;
    std::vector<kestrel::TimedPoint> points;
    if (!timedPointsFrom(msg, points, chk)) {
      error = std::string(what) + " refused: " + chk.summary() + "; goal unchanged";
      return nullptr;
    }
    if (points.size() == 1 && points[0].time == 0.0) {  // a single point at once: go there
      single = points[0];
      return nullptr;
    }
    kestrel::TimedPoint start;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      start = loop_.supervisor().planStart();
    }
    auto plan = kestrel::planThrough(start, points, chk);
    if (!plan) error = std::string(what) + " refused: " + chk.summary() + "; goal unchanged";
    return plan;
  }
  std::shared_ptr<const kestrel::Trajectory> planGoTo(const Eigen::Vector3d& target, double yaw, std::string& error) {
    const kestrel::CommandResult ok = loop_.supervisor().checkTarget(target, yaw);  // constant limits only
    if (!ok.accepted) {
      error = std::string("fly ") + ok.message.c_str();
      return nullptr;
    }
    kestrel::TimedPoint start;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      start = loop_.supervisor().planStart();
    }
    const kestrel::SupervisorParams& p = setup_.chain().supervisor;
    const double T = kestrel::smoothGoTo(start.position, start.yaw, target, yaw, p.fly_speed, p.fly_accel).duration();
    kestrel::TrajectoryEnd a, b;
    a.position = start.position;
    a.velocity = start.velocity;
    a.acceleration = start.acceleration;
    a.yaw = start.yaw;
    b.position = target;
    b.yaw = yaw;
    return std::make_shared<kestrel::QuinticTrajectory>(a, b, T);
  }
  // The envelope check before the lock (it samples the whole plan), then the supervisor.
  // seq: commands_ once it was accepted.
  kestrel::CommandResult follow(const std::shared_ptr<const kestrel::Trajectory>& plan, uint64_t* seq = nullptr) {
    const kestrel::EnvelopeCheck verdict = loop_.supervisor().check(*plan);
    std::lock_guard<std::mutex> lock(mutex_);
    kestrel::CommandResult r = loop_.supervisor().followTrajectory(plan, verdict);
    answer(r);
    if (seq) *seq = commands_;
    return r;
  }

  // command/trajectory: flown through its points (HermiteTrajectory).
  void onCommandTrajectory(const trajectory_msgs::MultiDOFJointTrajectory::ConstPtr& msg) {
    std::string error;
    std::optional<kestrel::TimedPoint> single;
    const auto plan = planThroughPoints(*msg, "command/trajectory", error, single);
    if (single) {
      std::lock_guard<std::mutex> lock(mutex_);
      answer(loop_.supervisor().goTo(single->position, single->yaw));
      return;
    }
    if (!plan) return refuseInput(error);
    follow(plan);
  }

  // The fly action. Goal: planned and handed to the supervisor as any
  // command; from then on updateFly() follows it in the status snapshots.
  using FlyServer = actionlib::SimpleActionServer<kestrel_msgs::FlyAction>;
  void flyEnd(bool success, double error, const std::string& message, bool preempted = false) {
    kestrel_msgs::FlyResult r;
    r.success = success;
    r.final_error = error;
    r.message = message;
    if (success) {
      ROS_INFO("fly: %s", message.c_str());
      fly_server_->setSucceeded(r, message);
    } else if (preempted) {
      ROS_INFO("fly: %s", message.c_str());
      fly_server_->setPreempted(r, message);
    } else {
      ROS_WARN("fly: %s", message.c_str());
      fly_server_->setAborted(r, message);
    }
    fly_plan_.reset();
  }
  void onFlyGoal() {
    const auto goal = fly_server_->acceptNewGoal();
    fly_plan_.reset();
    if (!goal) return;
    std::string error;
    std::shared_ptr<const kestrel::Trajectory> plan;
    if (goal->type == kestrel_msgs::FlyGoal::GOTO) {
      plan = planGoTo(Eigen::Vector3d(goal->position.x, goal->position.y, goal->position.z), goal->yaw, error);
    } else if (goal->type == kestrel_msgs::FlyGoal::TRAJECTORY) {
      std::optional<kestrel::TimedPoint> single;
      plan = planThroughPoints(goal->trajectory, "fly trajectory", error, single);
      if (single) plan = planGoTo(single->position, single->yaw, error);
    } else {
      error = "fly refused: type " + std::to_string(goal->type) + " is not known (GOTO 0 or TRAJECTORY 1)";
    }
    if (!plan) {
      refuseInput(error);
      return flyEnd(false, NAN, error);
    }
    const kestrel::CommandResult r = follow(plan, &fly_commands_);
    if (!r.accepted) return flyEnd(false, NAN, std::string("fly ") + r.message.c_str());
    fly_plan_ = plan;
    fly_end_ = plan->at(plan->duration()).position;
    fly_ended_at_ = -1.0;
  }
  void onFlyPreempt() {
    if (fly_server_->isNewGoalAvailable()) return;  // the new goal takes over (onFlyGoal)
    kestrel::CommandResult r;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      r = loop_.supervisor().hold();
      answer(r);
    }
    flyEnd(false, (last_position_ - fly_end_).norm(), std::string("cancelled: ") + r.message.c_str(), true);
  }
  // One status snapshot: feedback while the plan runs, the result once it
  // has ended (at the end point: succeeded) or something else took over.
  void updateFly(const StatusSnapshot& n) {
    if (!fly_plan_ || !fly_server_->isActive() || n.commands < fly_commands_) return;  // none, or before it
    const double dist = (n.position - fly_end_).norm();
    if (n.commands > fly_commands_) return flyEnd(false, dist, "aborted: another command took over");
    if (n.state != kestrel::FlightState::kFlying)
      return flyEnd(false, dist, std::string("aborted: the vehicle is ") + kestrel::toString(n.state));
    kestrel_msgs::FlyFeedback fb;
    fb.tracking_error = (n.position - n.reference).norm();
    fb.distance_to_go = dist;
    const double T = fly_plan_->duration();
    if (n.trajectory == fly_plan_.get()) {
      const double tau = n.trajectory_start < 0.0 ? 0.0 : std::clamp(n.reference_time - n.trajectory_start, 0.0, T);
      fb.progress = T > 0.0 ? tau / T : 1.0;
      fb.time_left = T - tau;
      fly_server_->publishFeedback(fb);
      return;
    }
    // Ended: the supervisor holds the plan's end point, unless its monitor took over.
    if (n.trajectory || n.velocity_mode || (n.goal - fly_end_).norm() > 1e-9)
      return flyEnd(false, dist, "aborted: the envelope monitor took over (" + std::string(n.envelope_event.c_str()) + ")");
    if (fly_ended_at_ < 0.0) fly_ended_at_ = n.t;
    fb.progress = 1.0;
    fb.time_left = 0.0;
    fly_server_->publishFeedback(fb);
    if (n.at_goal)
      return flyEnd(true, dist, kestrel::CommandMessage::format("at the end point, %.3f m from it", dist).c_str());
    const double timeout = setup_.chain().supervisor.fly_settle_timeout;
    if (n.t - fly_ended_at_ > timeout)
      flyEnd(false, dist,
             kestrel::CommandMessage::format("aborted: %.3f m from the end point %g s after the plan ended "
                                    "(supervisor.fly_settle_timeout)",
                                    dist, timeout)
                 .c_str());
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
  std::vector<std::string> peer_names_;
  std::vector<std::optional<kestrel::OtherVehicleTarget>> peer_targets_;  // ROS thread
  std::vector<kestrel::OtherVehicleTarget> heard_;                         // ROS thread, reused
  ros::Publisher status_pub_, markers_pub_;
  ros::CallbackQueue safety_queue_;  // before the services that use it
  std::vector<ros::ServiceServer> services_;
  ros::Subscriber goal_sub_;
  std::vector<ros::Subscriber> subs_;
  uint64_t commands_{0};  // accepted commands (mutex_)
  uint32_t refused_{0};   // refused commands and inputs (mutex_)
  // The fly action (ROS callback thread only).
  std::unique_ptr<FlyServer> fly_server_;
  std::shared_ptr<const kestrel::Trajectory> fly_plan_;  // null: no goal running
  Eigen::Vector3d fly_end_{Eigen::Vector3d::Zero()};
  uint64_t fly_commands_{0};  // commands_ once its plan was accepted
  double fly_ended_at_{-1.0};
  Eigen::Vector3d last_position_{Eigen::Vector3d::Zero()};  // of the last snapshot (ROS thread)
  int status_every_{100};
  LoopHandoff<StatusSnapshot> to_ros_{kHandoffCapacity, StatusSnapshot{}};
  // Live tuning: ROS thread -> loop (the accepted parameters), and the server.
  LoopHandoff<kestrel::PdPositionParams> tuning_{8, setup_.chain().position};
  kestrel::PdPositionParams tuned_{setup_.chain().position};
  std::unique_ptr<LiveTuning<kestrel_nodes::PositionConfig, kestrel::PdPositionParams>> live_;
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
