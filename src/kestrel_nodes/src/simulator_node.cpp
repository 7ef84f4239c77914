// The simulator: integrates the vehicle (kestrel::SimulatedWorld: vehicle,
// wind, sensors) one tick at a time and publishes the sensors on LCM (IMU
// and rotor feedback every tick, delayed motion capture at its own rate). It is the clock of the whole system: /clock on ROS, and
// in lockstep mode it integrates k -> k+1 only once the motor command for
// tick k has arrived. Ground truth, tf, trail and vehicle markers on ROS.
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <memory>

#include "kestrel/chain/chain_config.hpp"
#include "kestrel/sim/simulated_world.hpp"
#include "kestrel_log/tick_log.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/node_main.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/realtime_clock.hpp"
#include "kestrel_nodes/receive.hpp"
#include "kestrel_nodes/ros_convert.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"
#include "kestrel_nodes/visualisation.hpp"

using namespace kestrel_nodes;

namespace {

class SimulatorNode {
 public:
  SimulatorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeSetup& s)
      : setup_(s),
        world_(s.chain()),  // its world part (WorldConfig)
        sim_(world_.sim()),
        bus_(s.links(), s.vehicle()),
        codec_(s.chain().truth.rotorCount()),
        ticks_(s.lockstep()),
        command_(ticks_) {
    // ~duration > 0 overrides the scenario's duration_s (0: run until stopped).
    pnh.param("duration", duration_, 0.0);
    if (!(duration_ > 0.0)) duration_ = s.scenario.duration_s;
    pnh.param("resend_timeout_ms", resend_timeout_ms_, 200);
    double viz_rate = 50.0, clock_rate = 250.0;
    pnh.param("viz_rate_hz", viz_rate, viz_rate);
    pnh.param("clock_rate_hz", clock_rate, clock_rate);
    if (!(viz_rate > 0.0) || !(clock_rate > 0.0) || !(duration_ >= 0.0) || resend_timeout_ms_ < 1) {
      ROS_FATAL("simulator: ~viz_rate_hz and ~clock_rate_hz must be > 0, ~duration >= 0, ~resend_timeout_ms >= 1");
      std::exit(2);
    }
    viz_every_ = std::max(1, static_cast<int>(std::lround(1.0 / (viz_rate * s.dt()))));
    clock_every_ = std::max(1, static_cast<int>(std::lround(1.0 / (clock_rate * s.dt()))));
    std::string log_file;
    if (pnh.getParam("log_file", log_file) && !log_file.empty()) {
      log_ = std::make_unique<kestrel_log::TickLog>(log_file, s.chain().truth.rotorCount(), false);
      if (!log_->good()) {
        ROS_FATAL("simulator: cannot write ~log_file %s", log_file.c_str());
        std::exit(2);
      }
    }
    stopped_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.chain().truth.rotorCount()));
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth/odometry", 10);
    path_pub_ = nh.advertise<nav_msgs::Path>("path", 2);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 2, true);
    rotor_pub_ = nh.advertise<std_msgs::Float64MultiArray>("rotor_speeds", 10);
    // Tick k -> k+1 under the motor command of tick k (lockstep), the newest (realtime).
    receive<kestrel_lcm::motor_command_t>(bus_, "motor_command", codec_, command_);
  }

  void run() {
    markers_pub_.publish(vehicleMarkers(sim_.vehicle(), setup_.vehicle() + "/base_link"));
    if (setup_.lockstep()) runLockstep();
    else runRealtime();
    if (log_) log_->flush();
  }

 private:
  bool done() const { return !ros::ok() || (duration_ > 0.0 && sim_.time() >= duration_ - 1e-9); }

  void runLockstep() {
    while (!done()) {
      publishTick();
      while (ros::ok() && !ticks_.ready()) {
        if (bus_.poll(resend_timeout_ms_) == 0 && !ticks_.ready()) repeatSensors();  // nothing came: repeat the tick
      }
      advance();
    }
  }

  void runRealtime() {
    RealtimeClock clock(setup_.dt());
    int64_t late_ticks = 0;
    while (!done()) {
      publishTick();
      clock.sleepToNextTick();  // a late tick is caught up, the average rate stays exact
      bus_.poll(0);
      const TickMessage<MotorCommand>* c = command_.forTick(sim_.tick());
      if (!c || c->tick < sim_.tick() - 5) ++late_ticks;
      advance();
    }
    if (late_ticks > 0) ROS_WARN("simulator: %ld ticks ran on a motor command older than 5 ms", static_cast<long>(late_ticks));
  }

  // Integrates the current tick under its motor command (motors stopped
  // until the first comes).
  void advance() {
    const TickMessage<MotorCommand>* c = command_.forTick(sim_.tick());
    const Eigen::VectorXd& commands = c ? c->value.command : stopped_;
    if (log_) log_->write(kestrel_log::simulatorRecord(sim_, commands, world_.wind()));
    world_.step(commands);
    ticks_.advance();
  }

  void publishTick() {
    publishSensors();
    const int64_t k = sim_.tick();
    if (k % clock_every_ == 0) {
      rosgraph_msgs::Clock c;
      c.clock = ros::Time(sim_.time());
      clock_pub_.publish(c);
    }
    if (k % viz_every_ == 0) publishViz();
  }

  // Sampled once per tick: a repeated tick republishes the same readings.
  void publishSensors() {
    const kestrel::SensorFrame& f = world_.sense();
    bus_.publish("imu", codec_.encode(f.tick, f.t, ImuMessage{f.imu, sim_.state()}));
    bus_.publish("rotor_feedback", codec_.encode(f.tick, f.t, RotorFeedback{f.rotor_speed, f.rotor_power}));
    bus_.publish("mocap", codec_.encode(f.tick, f.t, f.mocap));
  }
  void repeatSensors() {
    for (const char* link : {"imu", "rotor_feedback", "mocap"}) bus_.republish(link);
  }

  void publishViz() {
    const kestrel::RigidBodyState& x = sim_.state();
    const double t = sim_.time();
    const std::string frame = setup_.vehicle() + "/base_link";
    odom_pub_.publish(toOdometry(t, frame, x.position, x.velocity, x.attitude, x.angular_velocity));
    tf_.sendTransform(toTransform(t, frame, x.position, x.attitude));
    std_msgs::Float64MultiArray r;
    r.data = toStd(sim_.rotorSpeeds());
    rotor_pub_.publish(r);
    path_pub_.publish(trail_.add(t, x.position, x.attitude));
  }

  const NodeSetup& setup_;
  kestrel::SimulatedWorld world_;
  const kestrel::Simulator& sim_;
  LcmBus bus_;
  LcmCodec codec_;
  TickScheduler ticks_;
  Join<MotorCommand> command_;
  Eigen::VectorXd stopped_;
  double duration_{0.0};
  int resend_timeout_ms_{200};
  int viz_every_{20};
  int clock_every_{4};
  std::unique_ptr<kestrel_log::TickLog> log_;
  ros::Publisher clock_pub_, odom_pub_, path_pub_, markers_pub_, rotor_pub_;
  tf2_ros::TransformBroadcaster tf_;
  Trail trail_;
};

}  // namespace

int main(int argc, char** argv) { return nodeMain<SimulatorNode>(argc, argv, "simulator"); }
