// The simulator: integrates the vehicle (kestrel::SimulatedWorld: vehicle,
// wind, sensors) one tick at a time and publishes the sensors on LCM (IMU
// and rotor feedback every tick, delayed motion capture at its own rate). It is the clock of the whole system: /clock on ROS, and
// in lockstep mode it integrates k -> k+1 only once the motor command for
// tick k has arrived. Ground truth, tf, trail and vehicle markers on ROS.
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_ros/transform_broadcaster.h>
#include <time.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <fstream>
#include <memory>

#include "kestrel/chain/in_process_chain.hpp"
#include "kestrel/sim/simulated_world.hpp"
#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_lcm/mocap_t.hpp"
#include "kestrel_lcm/motor_command_t.hpp"
#include "kestrel_lcm/rotor_feedback_t.hpp"
#include "kestrel_nodes/convert.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_log/tick_log.hpp"

using namespace kestrel_nodes;

namespace {

timespec addNs(timespec t, int64_t ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
  return t;
}

class SimulatorNode {
 public:
  SimulatorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeSetup& s)
      : setup_(s), world_(kestrel::worldConfig(s.chain)), sim_(world_.sim()), bus_(s.links, s.vehicle) {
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
    viz_every_ = std::max(1, static_cast<int>(std::lround(1.0 / (viz_rate * s.dt))));
    clock_every_ = std::max(1, static_cast<int>(std::lround(1.0 / (clock_rate * s.dt))));
    std::string log_file;
    if (pnh.getParam("log_file", log_file) && !log_file.empty()) {
      log_ = std::make_unique<kestrel_log::TickLog>(log_file, s.chain.truth.rotorCount(), false);
      if (!log_->good()) {
        ROS_FATAL("simulator: cannot write ~log_file %s", log_file.c_str());
        std::exit(2);
      }
    }
    commands_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.chain.truth.rotorCount()));
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth/odometry", 10);
    path_pub_ = nh.advertise<nav_msgs::Path>("path", 2);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 2, true);
    rotor_pub_ = nh.advertise<std_msgs::Float64MultiArray>("rotor_speeds", 10);
    path_.header.frame_id = "world";
    bus_.subscribe<kestrel_lcm::motor_command_t>("motor_command", [this](const auto& m) { onCommand(m); });
  }

  void run() {
    publishMarkers();
    if (setup_.lockstep()) runLockstep();
    else runRealtime();
    if (log_) log_->flush();
  }

 private:
  void onCommand(const kestrel_lcm::motor_command_t& m) {
    if (m.n != commands_.size()) {
      ROS_ERROR_THROTTLE(1.0, "simulator: motor command with %d rotors refused (vehicle has %ld)", m.n,
                         static_cast<long>(commands_.size()));
      return;
    }
    Eigen::VectorXd c = toEigen(m.command);
    if (!c.allFinite()) {
      ROS_ERROR_THROTTLE(1.0, "simulator: non-finite motor command refused");
      return;
    }
    if (setup_.lockstep() && m.tick != sim_.tick()) return;  // stale duplicate
    commands_ = c;
    command_tick_ = m.tick;
  }

  bool done() const { return !ros::ok() || (duration_ > 0.0 && sim_.time() >= duration_ - 1e-9); }

  void runLockstep() {
    while (!done()) {
      publishTick();
      while (ros::ok() && command_tick_ != sim_.tick()) {
        if (bus_.poll(resend_timeout_ms_) == 0 && command_tick_ != sim_.tick()) publishSensors();  // repeat tick
      }
      advance();
    }
  }

  void runRealtime() {
    const int64_t period_ns = static_cast<int64_t>(std::llround(setup_.dt * 1e9));
    timespec deadline;
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    int64_t late_ticks = 0;
    while (!done()) {
      publishTick();
      deadline = addNs(deadline, period_ns);
      // Absolute deadlines: a late tick is caught up, the average rate stays exact.
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
      bus_.poll(0);
      if (command_tick_ < sim_.tick() - 5) ++late_ticks;
      advance();
    }
    if (late_ticks > 0) ROS_WARN("simulator: %ld ticks ran on a motor command older than 5 ms", static_cast<long>(late_ticks));
  }

  void advance() {
    if (log_) log_->write(kestrel_log::simulatorRecord(sim_, commands_, world_.wind()));
    world_.step(commands_);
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

  void publishSensors() {
    // Sampled once per tick: a repeated tick republishes the same readings.
    const kestrel::SensorFrame& f = world_.sense();
    kestrel_lcm::imu_t imu{};
    imu.tick = f.tick;
    imu.t = f.t;
    toArray(f.imu.gyro, imu.gyro);
    toArray(f.imu.specific_force, imu.specific_force);
    toArray(sim_.state().attitude, imu.truth_attitude);
    toArray(sim_.state().angular_velocity, imu.truth_angular_velocity);
    bus_.publish("imu", imu);

    kestrel_lcm::rotor_feedback_t fb{};
    fb.tick = f.tick;
    fb.t = f.t;
    fb.n = static_cast<int32_t>(f.rotor_speed.size());
    fb.speed = toStd(f.rotor_speed);
    fb.power = toStd(f.rotor_power);
    bus_.publish("rotor_feedback", fb);

    kestrel_lcm::mocap_t m{};
    m.tick = f.tick;
    m.t = f.t;
    m.has_measurement = f.mocap.has_value();
    m.attitude[0] = 1.0;
    if (f.mocap) {
      m.stamp = f.mocap->stamp;
      toArray(f.mocap->position, m.position);
      toArray(f.mocap->attitude, m.attitude);
    }
    bus_.publish("mocap", m);
  }

  void publishViz() {
    const kestrel::RigidBodyState& x = sim_.state();
    const double t = sim_.time();
    const std::string frame = setup_.vehicle + "/base_link";
    odom_pub_.publish(toOdometry(t, frame, x.position, x.velocity, x.attitude, x.angular_velocity));
    tf_.sendTransform(toTransform(t, frame, x.position, x.attitude));
    std_msgs::Float64MultiArray r;
    r.data = toStd(sim_.rotorSpeeds());
    rotor_pub_.publish(r);
    // Trail: one pose per 5 cm travelled, capped.
    if (path_.poses.empty() || (x.position - last_path_point_).norm() > 0.05) {
      geometry_msgs::PoseStamped p;
      p.header.stamp = ros::Time(t);
      p.header.frame_id = "world";
      p.pose = toPose(x.position, x.attitude);
      path_.poses.push_back(p);
      if (path_.poses.size() > 5000) path_.poses.erase(path_.poses.begin());
      last_path_point_ = x.position;
    }
    path_.header.stamp = ros::Time(t);
    path_pub_.publish(path_);
  }

  // Body and rotors drawn in the body frame, so rviz moves them with tf.
  void publishMarkers() {
    const kestrel::VehicleParams& v = sim_.vehicle();
    const std::string frame = setup_.vehicle + "/base_link";
    visualization_msgs::MarkerArray a;
    int id = 0;
    auto base = [&](const std::string& ns, int type) {
      visualization_msgs::Marker m;
      m.header.frame_id = frame;
      m.ns = ns;
      m.id = id++;
      m.type = type;
      m.action = visualization_msgs::Marker::ADD;
      m.frame_locked = true;
      m.pose.orientation.w = 1.0;
      m.color.a = 1.0f;
      return m;
    };
    visualization_msgs::Marker hub = base("body", visualization_msgs::Marker::CUBE);
    hub.scale.x = 0.10; hub.scale.y = 0.10; hub.scale.z = 0.04;
    hub.color.r = 0.85f; hub.color.g = 0.85f; hub.color.b = 0.9f;
    a.markers.push_back(hub);
    visualization_msgs::Marker front = base("body", visualization_msgs::Marker::ARROW);
    front.scale.x = 0.15; front.scale.y = 0.02; front.scale.z = 0.02;
    front.color.r = 1.0f; front.color.g = 0.2f; front.color.b = 0.2f;
    a.markers.push_back(front);
    for (const kestrel::RotorGeometry& r : v.rotors) {
      visualization_msgs::Marker arm = base("arms", visualization_msgs::Marker::LINE_LIST);
      arm.scale.x = 0.015;
      arm.color.r = arm.color.g = arm.color.b = 0.6f;
      arm.points.push_back(toPoint(Eigen::Vector3d::Zero()));
      arm.points.push_back(toPoint(r.position));
      a.markers.push_back(arm);
      visualization_msgs::Marker disc = base("rotors", visualization_msgs::Marker::CYLINDER);
      disc.pose.position = toPoint(r.position + Eigen::Vector3d(0, 0, 0.01));
      disc.scale.x = disc.scale.y = 0.16; disc.scale.z = 0.01;
      // Counter-clockwise rotors blue, clockwise rotors orange.
      disc.color.r = r.spin > 0 ? 0.2f : 1.0f;
      disc.color.g = r.spin > 0 ? 0.5f : 0.55f;
      disc.color.b = r.spin > 0 ? 1.0f : 0.1f;
      disc.color.a = 0.7f;
      a.markers.push_back(disc);
    }
    markers_pub_.publish(a);
  }

  const NodeSetup& setup_;
  kestrel::SimulatedWorld world_;
  const kestrel::Simulator& sim_;
  LcmBus bus_;
  Eigen::VectorXd commands_;
  int64_t command_tick_{-1};
  double duration_{0.0};
  int resend_timeout_ms_{200};
  int viz_every_{20};
  int clock_every_{4};
  std::unique_ptr<kestrel_log::TickLog> log_;
  ros::Publisher clock_pub_, odom_pub_, path_pub_, markers_pub_, rotor_pub_;
  tf2_ros::TransformBroadcaster tf_;
  nav_msgs::Path path_;
  Eigen::Vector3d last_path_point_{Eigen::Vector3d::Zero()};
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "simulator");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const NodeSetup setup = loadNodeSetup("simulator");
  SimulatorNode node(nh, pnh, setup);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  node.run();
  return 0;
}
