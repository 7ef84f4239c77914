// The simulator: integrates the vehicle (kestrel::SimulatedWorld: vehicle,
// wind, sensors) one tick at a time and publishes the sensors on LCM (IMU
// and rotor feedback every tick, delayed motion capture at its own rate). It
// is the clock of the whole system: /clock on ROS, and in lockstep mode it
// integrates k -> k+1 only once the motor command for tick k has arrived.
// Ground truth, tf, trail, vehicle and rotor markers on ROS, built on the ROS
// thread from snapshots the loop hands over (loop_handoff.hpp).
//
// Realtime (docs/realtime.md): tick k starts on the wall clock, its sensors
// go out stamped with that time (origin_ns), and k -> k+1 is integrated as
// soon as the motor command of tick k is back, or under the newest earlier
// command (zero-order hold, counted as zoh_ticks) when it is not back by the
// end of the tick and at least one tick after the sensors went out. Behind
// schedule by up to ~max_catch_up_ms (default 10 ms) the ticks follow each
// other at once until the schedule is met again, each still waiting for its
// own command (closed loop: never an open-loop burst); further behind (the
// host stalled us for long) the schedule moves instead: the world pauses
// with the host (slipped_ticks, slip_us). The command's latency from the
// sensor sample is measured on arrival (imu_to_motor_us at the kernel's
// receive stamp, imu_to_motor_loop_us when the loop took it in), the tick's
// start lateness is period_jitter_us.
//
// In a fleet (docs/swarm.md) one simulator publishes /clock (~publish_clock)
// and every one its own time on sim_time; in lockstep each waits before a
// tick until no peer (~peers, their names) is more than ~max_lead_s behind
// (peer_clock.hpp), so the fleet shares one time (peer_wait_us); in
// realtime they only start together (then each follows the wall clock).
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

#include "kestrel/chain/chain_config.hpp"
#include "kestrel/sim/simulated_world.hpp"
#include "kestrel_log/tick_log.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/loop_handoff.hpp"
#include "kestrel_nodes/node_main.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/peer_clock.hpp"
#include "kestrel_nodes/receive.hpp"
#include "kestrel_nodes/ros_convert.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"
#include "kestrel_nodes/visualisation.hpp"

using namespace kestrel_nodes;

namespace {

// What the ROS thread draws, handed over by the loop at the viz rate.
struct VizSnapshot {
  double t{0.0};
  kestrel::RigidBodyState state;
  Eigen::VectorXd rotor_speeds;
};

class SimulatorNode {
 public:
  SimulatorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeSetup& s)
      : setup_(s),
        world_(s.chain()),  // its world part (WorldConfig)
        sim_(world_.sim()),
        bus_(s.links(), s.vehicle(), s.injected_loss, s.simulator_on_this_host),
        imu_out_(bus_.outlet("imu")),
        feedback_out_(bus_.outlet("rotor_feedback")),
        mocap_out_(bus_.outlet("mocap")),
        codec_(s.chain().truth.rotorCount()),
        ticks_(s.lockstep(), s.dt()),
        command_(ticks_),
        period_ns_(static_cast<int64_t>(std::llround(s.dt() * 1e9))),
        viz_(kHandoffCapacity, VizSnapshot{0.0, sim_.state(), sim_.rotorSpeeds()}),
        tick_lateness_(ticks_.timing().histogram("period_jitter_us", 1.0, 20000)),
        imu_to_motor_(ticks_.timing().histogram("imu_to_motor_us", 1.0, 20000)),
        imu_to_motor_loop_(ticks_.timing().histogram("imu_to_motor_loop_us", 1.0, 20000)),
        zoh_ticks_(ticks_.timing().counter("zoh_ticks")),
        slipped_ticks_(ticks_.timing().counter("slipped_ticks")),
        slip_us_(ticks_.timing().counter("slip_us")),
        sim_ticks_(ticks_.timing().counter("ticks")),
        steady_ticks_(ticks_.timing().counter("steady_ticks")),
        steady_wall_us_(ticks_.timing().counter("steady_wall_us")),
        resent_ticks_(ticks_.timing().counter("resent_ticks")),
        command_timeout_ticks_count_(ticks_.timing().counter("motor_command_timeout_ticks")),
        peer_wait_us_(ticks_.timing().counter("peer_wait_us")),
        peer_max_lead_us_(ticks_.timing().counter("peer_max_lead_us")),
        peers_(loadPeerNames(pnh, "simulator"), peerOptions(pnh)) {
    // ~duration > 0 overrides the scenario's duration_s (0: run until stopped).
    pnh.param("duration", duration_, 0.0);
    if (!(duration_ > 0.0)) duration_ = s.scenario.duration_s;
    pnh.param("resend_timeout_ms", resend_timeout_ms_, 200);
    double max_catch_up_ms = 10.0;
    pnh.param("max_catch_up_ms", max_catch_up_ms, max_catch_up_ms);
    if (!(max_catch_up_ms >= 0.0 && max_catch_up_ms <= 1000.0)) {
      ROS_FATAL("simulator: ~max_catch_up_ms must be in [0, 1000] (got %g)", max_catch_up_ms);
      std::exit(2);
    }
    max_behind_ns_ = static_cast<int64_t>(max_catch_up_ms * 1e6);
    // A motor command older than this stops the motors (they spin down
    // through the motor model), as an ESC stops on signal loss; until then
    // the newest is held (zero-order hold, zoh_ticks), as a stalled ESC's
    // PWM timer keeps its duty cycle. 1.2 s: a link loss or an ESC stall of
    // up to 1 s (what the failsafe design covers, docs/safety.md) is
    // bridged, an ESC that is gone stops the motors.
    double command_timeout_ms = 1200.0;
    pnh.param("motor_command_timeout_ms", command_timeout_ms, command_timeout_ms);
    if (!(command_timeout_ms >= 1.0 && command_timeout_ms <= 10000.0)) {
      ROS_FATAL("simulator: ~motor_command_timeout_ms must be in [1, 10000] (got %g)", command_timeout_ms);
      std::exit(2);
    }
    command_timeout_ticks_ = std::max<int64_t>(1, std::llround(command_timeout_ms * 1e-3 / s.dt()));
    // /clock at 100 Hz of wall time, as gazebo_ros's pub_clock_frequency:
    // every node subscribes to it (use_sim_time), so each message wakes two
    // threads in each of them; at 200 Hz that was about 0.04 of a core of
    // the realtime chain's 0.31 (docs/realtime.md, "One wake-up per tick").
    double viz_rate = 50.0, clock_rate = 100.0;
    pnh.param("viz_rate_hz", viz_rate, viz_rate);
    pnh.param("clock_rate_hz", clock_rate, clock_rate);
    if (!(viz_rate > 0.0) || !(clock_rate > 0.0) || !(duration_ >= 0.0) || resend_timeout_ms_ < 1) {
      ROS_FATAL("simulator: ~viz_rate_hz and ~clock_rate_hz must be > 0, ~duration >= 0, ~resend_timeout_ms >= 1");
      std::exit(2);
    }
    viz_every_ = std::max(1, static_cast<int>(std::lround(1.0 / (viz_rate * s.dt()))));
    // The trail shows the last seconds flown, not the whole flight: a long
    // flight's path would hide where the vehicle is going.
    double trail_s = kDefaultTrailWindow;
    pnh.param("trail_s", trail_s, trail_s);
    if (!(trail_s >= 0.1 && trail_s <= 3600.0)) {
      ROS_FATAL("simulator: ~trail_s must be in [0.1, 3600] s (got %g)", trail_s);
      std::exit(2);
    }
    trail_ = Trail(trail_s);
    std::string log_file;
    if (pnh.getParam("log_file", log_file) && !log_file.empty()) {
      log_ = std::make_unique<kestrel_log::TickLog>(log_file, s.chain().truth.rotorCount(), false);
      if (!log_->good()) {
        ROS_FATAL("simulator: cannot write ~log_file %s", log_file.c_str());
        std::exit(2);
      }
    }
    stopped_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.chain().truth.rotorCount()));
    feedback_.speed = stopped_;
    feedback_.power = stopped_;
    pnh.param("publish_clock", publish_clock_, true);
    if (publish_clock_) clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    sim_time_pub_ = nh.advertise<rosgraph_msgs::Clock>("sim_time", 10);
    for (size_t i = 0; i < peers_.names().size(); ++i)
      peer_subs_.push_back(nh.subscribe<rosgraph_msgs::Clock>(
          "/" + peers_.names()[i] + "/sim_time", 10,
          [this, i](const rosgraph_msgs::Clock::ConstPtr& c) { peers_.heard(i, c->clock.toSec(), monotonicNs()); }));
    if (!peers_.names().empty())
      ROS_INFO("simulator: %zu peers; in lockstep at most %.3f s ahead of any", peers_.names().size(),
               peers_.options().max_lead_s);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth/odometry", kHandoffCapacity);
    path_pub_ = nh.advertise<nav_msgs::Path>("path", 2);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 2, true);
    rotor_markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("rotor_markers", 2);
    rotor_pub_ = nh.advertise<std_msgs::Float64MultiArray>("rotor_speeds", kHandoffCapacity);
    // /clock at a wall-clock rate and the viz at its sim-time rate, both
    // from the ROS thread: the loop only stores the time and hands snapshots
    // over (loop_handoff.hpp: drained once a viz period in realtime).
    clock_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / clock_rate), [this](const ros::WallTimerEvent&) { publishClock(); });
    viz_timer_ = nh.createWallTimer(ros::WallDuration(handoffDrainPeriod(s.lockstep(), viz_every_ * s.dt())),
                                    [this](const ros::WallTimerEvent&) { publishViz(); });
    // Tick k -> k+1 under the motor command of tick k. Its latency from the
    // sensor sample: to the kernel's receive stamp (the ESC's send reaching
    // this socket; what an outside listener on the link sees), and to the
    // moment this loop took it in (adds the simulator's own wake-up).
    command_.setName("motor_command");
    receiveInto<kestrel_lcm::motor_command_t, MotorCommand>(
        bus_, "motor_command", codec_, [this](int64_t tick, double t, const MotorCommand& c, int64_t origin_ns) {
          if (bus_.injectedLoss("motor_command", t)) return command_.drop(tick, t, origin_ns);
          if (tick == sim_.tick() && !command_.at(tick) && origin_ns > 0) {
            const int64_t taken = monotonicNs();
            const int64_t received = bus_.receivedNs() > 0 ? bus_.receivedNs() : taken;
            imu_to_motor_.add(static_cast<double>(received - origin_ns) * 1e-3);
            imu_to_motor_loop_.add(static_cast<double>(taken - origin_ns) * 1e-3);
          }
          command_.put(tick, t, c, origin_ns);
        });
    // Sized once: the loop's encodes reuse the storage.
    codec_.encode(TickStamp{}, feedback_, feedback_msg_);
    countAllocations(ticks_, s);
  }

  void run() {
    markers_pub_.publish(vehicleMarkers(sim_.vehicle(), setup_.vehicle() + "/base_link"));
    if (setup_.lockstep()) runLockstep();
    else runRealtime();
    alloc::disarm();  // what follows the loop is shutdown
    if (log_) log_->flush();
    if (viz_.dropped() > 0) ROS_WARN("simulator: %ld viz snapshots dropped (ROS thread behind)", static_cast<long>(viz_.dropped()));
  }
  void report(TimingReport& r) const {
    ticks_.report(r);
    bus_.report(r);
    r.counters.emplace_back("viz_dropped", viz_.dropped());
    r.watchdog = watchdog_state_.load(std::memory_order_relaxed);
  }

 private:
  bool done() const { return !ros::ok() || (duration_ > 0.0 && sim_.time() >= duration_ - 1e-9); }
  bool commandHere() const { return command_.at(sim_.tick()) != nullptr; }

  void runLockstep() {
    while (!done()) {
      waitForPeers();
      notePeerLead();
      publishTick(monotonicNs());
      mocap_out_.publish(mocap_msg_);
      bool resent = false;
      while (ros::ok() && !ticks_.ready()) {
        if (bus_.poll(resend_timeout_ms_) == 0 && !ticks_.ready()) {  // nothing came: repeat the tick
          repeatSensors();
          resent = true;
        }
      }
      if (resent) LoopTiming::increment(resent_ticks_);
      advance(!resent);
    }
  }

  // Lockstep in a fleet: tick k starts once no live peer is more than
  // max_lead_s behind (peer_clock.hpp). Checked every 0.2 ms: the peers
  // publish their time at the clock rate.
  void waitForPeers() {
    if (peers_.names().empty()) return;
    int64_t now = monotonicNs();
    if (peers_.mayStart(sim_.time(), now)) return;
    const int64_t from = now;
    int64_t said = now;
    const timespec nap{0, 200000};
    while (ros::ok() && !peers_.mayStart(sim_.time(), now)) {
      nanosleep(&nap, nullptr);
      now = monotonicNs();
      if (now - said > 5 * 1000000000LL) {
        const int i = peers_.holdingBack(sim_.time(), now);
        if (i >= 0) ROS_INFO("simulator: at %.3f s, waiting for peer '%s'", sim_.time(), peers_.names()[static_cast<size_t>(i)].c_str());
        said = now;
      }
    }
    LoopTiming::increment(peer_wait_us_, (now - from) / 1000);
  }

  // The largest lead over the slowest peer at a tick start, as the peers
  // last reported (peer_max_lead_us): the fleet's one time, measured where
  // it is kept (lockstep).
  void notePeerLead() {
    if (peers_.names().empty()) return;
    const int64_t lead_us = static_cast<int64_t>(std::llround(peers_.leadOverSlowest(sim_.time()) * 1e6));
    if (lead_us > peer_max_lead_us_.load(std::memory_order_relaxed)) peer_max_lead_us_.store(lead_us, std::memory_order_relaxed);
  }

  void runRealtime() {
    // A fleet starts together: each simulator's first tick waits until every
    // peer is heard (at most ~peer_startup_wait_s), so their wall-clock
    // schedules, and so their sim times, start within a clock message apart.
    waitForPeers();
    int64_t start = monotonicNs();  // when the current tick is due to start
    while (!done()) {
      const int64_t now = monotonicNs();
      const int64_t late = now - start;
      tick_lateness_.add(static_cast<double>(late > 0 ? late : 0) * 1e-3);
      if (late > max_behind_ns_) {  // the host stalled us for long: the world waits too
        LoopTiming::increment(slipped_ticks_);
        LoopTiming::increment(slip_us_, late / 1000);
        start = now;
      }
      publishTick(now);
      // The chain always has a whole tick to answer, even while catching up.
      const int64_t deadline = start + period_ns_;
      const int64_t answer_by = std::max(deadline, now + period_ns_);
      while (!commandHere() && monotonicNs() < answer_by && ros::ok()) bus_.pollUntil(answer_by);
      // Motion capture goes out once the onboard loop has answered: the
      // predictor has the uplink's ticks of slack, the send (and the wake-up
      // of the predictor's core) would sit on the IMU-to-motor path. Not in
      // lockstep: with no uplink delay configured, attitude tick k would
      // wait for the estimate of k, and so for this mocap.
      mocap_out_.publish(mocap_msg_);
      if (!commandHere()) LoopTiming::increment(zoh_ticks_);
      advance(true);  // under command k, or the newest earlier one
      bus_.pollUntil(deadline);  // at once when behind: the next tick follows
      start = deadline;
    }
  }

  // Integrates the current tick under its motor command (lockstep), the
  // newest up to it (realtime, or dropped by failure injection), motors
  // stopped until the first comes and when the newest is older than
  // ~motor_command_timeout_ms.
  // answered: the chain answered the tick without a resend (lockstep).
  void advance(bool answered) {
    ticks_.armAllocationCount(sim_.time());
    ticks_.prepare();
    const TickMessage<MotorCommand>* c = command_.forTick(sim_.tick());
    // The watchdog: the motor-command timeout, once a command has come.
    WatchdogState watchdog = c ? WatchdogState::kArmed : watchdog_state_.load(std::memory_order_relaxed);
    if (c && sim_.tick() - c->tick > command_timeout_ticks_) {
      c = nullptr;  // the ESC has gone quiet: motors stopped
      LoopTiming::increment(command_timeout_ticks_count_);
      watchdog = WatchdogState::kTripped;
    }
    watchdog_state_.store(watchdog, std::memory_order_relaxed);
    const Eigen::VectorXd& commands = c ? c->value.command : stopped_;
    if (log_) log_->write(kestrel_log::simulatorRecord(sim_, commands, world_.wind()));
    world_.step(commands);
    ticks_.advance();
    LoopTiming::increment(sim_ticks_);
    // The steady rate: ticks and wall time from the end of tick kSteadyFrom
    // on, after every node is up (the first ticks wait for them), to the
    // last tick the chain answered without a resend: a stall in the middle
    // of the flight counts, the end of a mission does not (once the position
    // controller has exited, the last ticks go round on resends, about 1 s,
    // until roslaunch stops the simulator).
    const int64_t now = monotonicNs();
    if (sim_.tick() == kSteadyFrom) steady_start_ns_ = now;
    if (steady_start_ns_ > 0 && answered) {
      steady_ticks_.store(sim_.tick() - kSteadyFrom, std::memory_order_relaxed);
      steady_wall_us_.store((now - steady_start_ns_) / 1000, std::memory_order_relaxed);
    }
  }

  void publishTick(int64_t origin_ns) {
    publishSensors(origin_ns);
    sim_time_.store(sim_.time(), std::memory_order_relaxed);
    if (sim_.tick() % viz_every_ == 0) {
      viz_snapshot_.t = sim_.time();
      viz_snapshot_.state = sim_.state();
      viz_snapshot_.rotor_speeds = sim_.rotorSpeeds();
      viz_.push(viz_snapshot_);
    }
  }

  // Sampled once per tick: a repeated tick republishes the same readings.
  // The IMU goes last: the attitude controller it wakes shares this CPU at
  // the same priority (config/realtime_fifo.yaml) and runs once this loop
  // waits, so whatever is sent after it sits on the IMU-to-motor path.
  void publishSensors(int64_t origin_ns) {
    const kestrel::SensorFrame& f = world_.sense();
    const TickStamp stamp{f.tick, f.t, origin_ns, 0};
    feedback_.speed = f.rotor_speed;
    feedback_.power = f.rotor_power;
    codec_.encode(stamp, feedback_, feedback_msg_);
    feedback_out_.publish(feedback_msg_);
    codec_.encode(stamp, f.mocap, mocap_msg_);  // sent by the loop (runLockstep, runRealtime)
    imu_.reading = f.imu;
    imu_.truth = sim_.state();
    codec_.encode(stamp, imu_, imu_msg_);
    imu_out_.publish(imu_msg_);
  }
  void repeatSensors() {
    imu_out_.republish();
    feedback_out_.republish();
    mocap_out_.republish();
  }

  // ROS thread.
  void publishClock() {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(sim_time_.load(std::memory_order_relaxed));
    if (publish_clock_) clock_pub_.publish(c);
    sim_time_pub_.publish(c);
  }
  static PeerClockOptions peerOptions(ros::NodeHandle& pnh) {
    PeerClockOptions o;
    pnh.param("max_lead_s", o.max_lead_s, o.max_lead_s);
    pnh.param("peer_startup_wait_s", o.startup_wait_s, o.startup_wait_s);
    if (!(o.max_lead_s >= 0.001 && o.max_lead_s <= 10.0) || !(o.startup_wait_s >= 0.0 && o.startup_wait_s <= 600.0)) {
      ROS_FATAL("simulator: refusing to start: ~max_lead_s must be in [0.001, 10] s and ~peer_startup_wait_s in [0, 600] s "
                "(got %g, %g)", o.max_lead_s, o.startup_wait_s);
      std::exit(2);
    }
    return o;
  }
  void publishViz() {
    while (viz_.pop(viz_drawn_)) {
      const kestrel::RigidBodyState& x = viz_drawn_.state;
      const double t = viz_drawn_.t;
      const std::string frame = setup_.vehicle() + "/base_link";
      odom_pub_.publish(toOdometry(t, frame, x.position, x.velocity, x.attitude, x.angular_velocity));
      tf_.sendTransform(toTransform(t, frame, x.position, x.attitude));
      std_msgs::Float64MultiArray r;
      r.data = toStd(viz_drawn_.rotor_speeds);
      rotor_pub_.publish(r);
      rotor_markers_pub_.publish(rotorMarkers(sim_.vehicle(), frame, viz_drawn_.rotor_speeds));
      path_pub_.publish(trail_.add(t, x.position, x.attitude));
    }
  }

  const NodeSetup& setup_;
  kestrel::SimulatedWorld world_;
  const kestrel::Simulator& sim_;
  LcmBus bus_;
  LcmBus::Outlet &imu_out_, &feedback_out_, &mocap_out_;
  LcmCodec codec_;
  TickScheduler ticks_;
  Join<MotorCommand> command_;
  int64_t period_ns_;
  int64_t max_behind_ns_{10000000};
  int64_t command_timeout_ticks_{250};
  std::atomic<WatchdogState> watchdog_state_{WatchdogState::kWaiting};  // for the diagnostics (ROS thread)
  LoopHandoff<VizSnapshot> viz_;
  VizSnapshot viz_snapshot_, viz_drawn_;
  Histogram& tick_lateness_;  // realtime: how late each tick started [us]
  Histogram& imu_to_motor_;       // sensors of tick k sent -> motor command k at the socket [us]
  Histogram& imu_to_motor_loop_;  // ... -> motor command k taken in by the loop [us]
  std::atomic<int64_t>& zoh_ticks_;
  std::atomic<int64_t>& slipped_ticks_;
  std::atomic<int64_t>& slip_us_;
  std::atomic<int64_t>& sim_ticks_;
  std::atomic<int64_t>& steady_ticks_;
  std::atomic<int64_t>& steady_wall_us_;
  std::atomic<int64_t>& resent_ticks_;  // lockstep: ticks whose sensors went out again (no answer in time)
  std::atomic<int64_t>& command_timeout_ticks_count_;  // realtime ticks flown with the motors stopped (ESC quiet)
  std::atomic<int64_t>& peer_wait_us_;  // lockstep: wall time spent waiting for peers
  std::atomic<int64_t>& peer_max_lead_us_;  // lockstep: the largest lead over the slowest peer at a tick start
  PeerClock peers_;
  bool publish_clock_{true};
  static constexpr int64_t kSteadyFrom = 1000;
  int64_t steady_start_ns_{0};
  std::atomic<double> sim_time_{0.0};
  ImuMessage imu_;
  RotorFeedback feedback_;
  kestrel_lcm::imu_t imu_msg_{};
  kestrel_lcm::rotor_feedback_t feedback_msg_{};
  kestrel_lcm::mocap_t mocap_msg_{};
  Eigen::VectorXd stopped_;
  double duration_{0.0};
  int resend_timeout_ms_{200};
  int viz_every_{20};
  std::unique_ptr<kestrel_log::TickLog> log_;
  std::vector<ros::Subscriber> peer_subs_;
  ros::Publisher clock_pub_, sim_time_pub_, odom_pub_, path_pub_, markers_pub_, rotor_pub_,
      rotor_markers_pub_;
  ros::WallTimer clock_timer_, viz_timer_;
  tf2_ros::TransformBroadcaster tf_;
  Trail trail_{kDefaultTrailWindow};
};

}  // namespace

int main(int argc, char** argv) { return nodeMain<SimulatorNode>(argc, argv, "simulator"); }
