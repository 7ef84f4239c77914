// The bridge: the fast LCM links republished as standard ROS messages, for
// rosbag, rostopic, rviz plugins and anything else that speaks ROS, at one
// message in ~decimation ticks (1..1000, default 10: 100 Hz of sim time
// from the 1 kHz loop), each stamped with its message's sim time t, so they
// line up with /clock in both time modes (docs/bridge.md).
//
//   imu                    sensor_msgs/Imu: gyro, specific force as
//                          linear_acceleration; orientation unknown
//                          (covariance[0] = -1): the IMU measures none, the
//                          truth is on ground_truth/odometry
//   rotor_speeds/measured  sensor_msgs/JointState (rotor_feedback): velocity =
//                          measured speed [rad/s], position empty
//   motor_commands         sensor_msgs/JointState (motor_command): effort =
//                          command, velocity = speed setpoint [rad/s]
//   wrench_setpoint        geometry_msgs/WrenchStamped (rotor_thrust_setpoint):
//                          the per-rotor thrust setpoints through the mixer's
//                          allocation matrix (kestrel::Mixer), i.e. the
//                          collective thrust (force.z) and torques the
//                          motors are asked for, body FLU
//
// It only listens: it sends nothing on LCM, so neither time mode waits for
// it. A message the bus or the codec refuses is counted (its diagnostics,
// refused_<link>_<reason>) and never republished. It publishes from its
// loop thread: unlike the five loop nodes it has no deadline to keep, and
// roscpp's publish only queues the message for the subscribers' threads.
#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>

#include <atomic>
#include <cstdlib>
#include <string>
#include <vector>

#include "kestrel/attitude/mixer.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/node_main.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/receive.hpp"

using namespace kestrel_nodes;

namespace {

constexpr int kMinDecimation = 1, kMaxDecimation = 1000, kDefaultDecimation = 10;
// Subscribers fall behind a lockstep chain several times faster than real
// time; a deep queue lets a recorder catch up instead of losing samples.
constexpr uint32_t kQueue = 1000;

// ~decimation, checked: a bad value stops the node, naming the parameter and its range.
int loadDecimation(ros::NodeHandle& pnh) {
  int d = kDefaultDecimation;
  if (pnh.hasParam("decimation") && !pnh.getParam("decimation", d)) {
    ROS_FATAL("bridge: ~decimation must be an integer in [%d, %d]", kMinDecimation, kMaxDecimation);
    std::exit(2);
  }
  if (d < kMinDecimation || d > kMaxDecimation) {
    ROS_FATAL("bridge: ~decimation must be in [%d, %d] (got %d)", kMinDecimation, kMaxDecimation, d);
    std::exit(2);
  }
  return d;
}

std::vector<std::string> jointNames(size_t rotors) {
  std::vector<std::string> names;
  for (size_t i = 0; i < rotors; ++i) names.push_back("rotor_" + std::to_string(i));
  return names;
}

class BridgeNode {
 public:
  BridgeNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeSetup& s)
      : rotors_(s.chain().nominal.rotorCount()),
        decimation_(loadDecimation(pnh)),
        mixer_(s.chain().nominal, s.chain().nominal.minRotorThrust(), s.chain().nominal.maxRotorThrust()),
        bus_(s.links(), s.vehicle(), s.injected_loss, s.simulator_on_this_host),
        codec_(rotors_),
        body_frame_(s.vehicle() + "/base_link") {
    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu", kQueue);
    speeds_pub_ = nh.advertise<sensor_msgs::JointState>("rotor_speeds/measured", kQueue);
    commands_pub_ = nh.advertise<sensor_msgs::JointState>("motor_commands", kQueue);
    wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("wrench_setpoint", kQueue);
    const std::vector<std::string> joints = jointNames(rotors_);
    speeds_.name = joints;
    commands_.name = joints;
    imu_.header.frame_id = body_frame_;
    imu_.orientation_covariance[0] = -1.0;  // REP-145: no orientation estimate
    wrench_.header.frame_id = body_frame_;
    ROS_INFO("bridge: %s's LCM links to ROS, one message in %d ticks (%.1f Hz of sim time)", s.vehicle().c_str(),
             decimation_, 1.0 / (s.dt() * decimation_));
    receiveInto<kestrel_lcm::imu_t, ImuMessage>(bus_, "imu", codec_, [this](int64_t k, double t, const ImuMessage& m, int64_t) {
      if (!due(k, last_imu_)) return;
      imu_.header.stamp = ros::Time(t);
      imu_.angular_velocity.x = m.reading.gyro.x();
      imu_.angular_velocity.y = m.reading.gyro.y();
      imu_.angular_velocity.z = m.reading.gyro.z();
      imu_.linear_acceleration.x = m.reading.specific_force.x();
      imu_.linear_acceleration.y = m.reading.specific_force.y();
      imu_.linear_acceleration.z = m.reading.specific_force.z();
      publish(imu_pub_, imu_, published_imu_);
    });
    receiveInto<kestrel_lcm::rotor_feedback_t, RotorFeedback>(
        bus_, "rotor_feedback", codec_, [this](int64_t k, double t, const RotorFeedback& m, int64_t) {
          if (!due(k, last_speeds_)) return;
          speeds_.header.stamp = ros::Time(t);
          speeds_.velocity.assign(m.speed.data(), m.speed.data() + m.speed.size());
          publish(speeds_pub_, speeds_, published_speeds_);
        });
    receiveInto<kestrel_lcm::motor_command_t, MotorCommand>(
        bus_, "motor_command", codec_, [this](int64_t k, double t, const MotorCommand& m, int64_t) {
          if (!due(k, last_commands_)) return;
          commands_.header.stamp = ros::Time(t);
          commands_.effort.assign(m.command.data(), m.command.data() + m.command.size());
          commands_.velocity.assign(m.speed_setpoint.data(), m.speed_setpoint.data() + m.speed_setpoint.size());
          publish(commands_pub_, commands_, published_commands_);
        });
    receiveInto<kestrel_lcm::rotor_thrust_setpoint_t, kestrel::RotorThrustSetpoint>(
        bus_, "rotor_thrust_setpoint", codec_, [this](int64_t k, double t, const kestrel::RotorThrustSetpoint& m, int64_t) {
          if (!due(k, last_wrench_)) return;
          const Eigen::Vector4d w = mixer_.allocationMatrix() * m.thrust;  // (T, tau_x, tau_y, tau_z)
          wrench_.header.stamp = ros::Time(t);
          wrench_.wrench.force.x = 0.0;
          wrench_.wrench.force.y = 0.0;
          wrench_.wrench.force.z = w[0];
          wrench_.wrench.torque.x = w[1];
          wrench_.wrench.torque.y = w[2];
          wrench_.wrench.torque.z = w[3];
          publish(wrench_pub_, wrench_, published_wrench_);
        });
  }

  // Until ROS shuts down: every message waiting, handled as it comes.
  void run() {
    while (ros::ok()) bus_.poll(20);
  }

  void report(TimingReport& r) const {
    bus_.report(r);
    r.counters.emplace_back("decimation", decimation_);
    r.counters.emplace_back("out_ros_imu", published_imu_.load(std::memory_order_relaxed));
    r.counters.emplace_back("out_ros_rotor_speeds_measured", published_speeds_.load(std::memory_order_relaxed));
    r.counters.emplace_back("out_ros_motor_commands", published_commands_.load(std::memory_order_relaxed));
    r.counters.emplace_back("out_ros_wrench_setpoint", published_wrench_.load(std::memory_order_relaxed));
  }

 private:
  // Whether an accepted message's tick is one the bridge republishes (the
  // bus counts what came in, in_<link>): a multiple of the decimation, and
  // newer than the last republished on that topic (a lockstep resend
  // repeats a tick; a topic's stamps only go forward).
  bool due(int64_t tick, int64_t& last) const {
    if (tick % decimation_ != 0 || tick <= last) return false;
    last = tick;
    return true;
  }
  template <typename Msg>
  static void publish(const ros::Publisher& pub, const Msg& m, std::atomic<int64_t>& published) {
    pub.publish(m);
    LoopTiming::increment(published);
  }

  const size_t rotors_;
  const int decimation_;
  const kestrel::Mixer mixer_;
  LcmBus bus_;
  LcmCodec codec_;
  const std::string body_frame_;
  ros::Publisher imu_pub_, speeds_pub_, commands_pub_, wrench_pub_;
  sensor_msgs::Imu imu_;
  sensor_msgs::JointState speeds_, commands_;
  geometry_msgs::WrenchStamped wrench_;
  int64_t last_imu_{-1}, last_speeds_{-1}, last_commands_{-1}, last_wrench_{-1};  // the last tick republished
  std::atomic<int64_t> published_imu_{0}, published_speeds_{0}, published_commands_{0}, published_wrench_{0};
};

}  // namespace

int main(int argc, char** argv) { return nodeMain<BridgeNode>(argc, argv, "bridge"); }
