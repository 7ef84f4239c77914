// The ROS bridge in lockstep (bridge.test, ~decimation 25): while the
// vehicle takes off, every bridged topic carries one message every
// `decimation` ticks of sim time, read from the stamps (rostopic hz would
// measure wall time, and lockstep runs faster than that), with no tick
// missing or repeated, and each message's values equal to those of the LCM
// message of its tick, read here from the bus. A non-finite IMU message sent
// on LCM is refused and counted by the bridge (its /diagnostics), never
// republished. The diagnostics of the flight: every node OK with its loop
// rate, the three watchdogs armed, the per-link counts and rates.
#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "diagnostics_client.hpp"
#include "flight_client.hpp"
#include "kestrel/attitude/mixer.hpp"
#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_lcm/motor_command_t.hpp"
#include "kestrel_lcm/rotor_feedback_t.hpp"
#include "kestrel_lcm/rotor_thrust_setpoint_t.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/node_setup.hpp"

namespace {

using Values = std::vector<double>;

// One topic's messages as they came (ROS side), and the LCM values of each
// decimated tick (LCM side).
struct Stream {
  std::vector<std::pair<double, Values>> ros;  // stamp [s], values
  std::map<int64_t, std::pair<double, Values>> lcm;  // tick -> t, values
};

class Recorder {
 public:
  void ros(const std::string& topic, const ros::Time& stamp, Values v) {
    std::lock_guard<std::mutex> l(m_);
    streams_[topic].ros.emplace_back(stamp.toSec(), std::move(v));
  }
  void lcm(const std::string& topic, int64_t tick, double t, Values v) {
    std::lock_guard<std::mutex> l(m_);
    streams_[topic].lcm[tick] = {t, std::move(v)};
  }
  Stream get(const std::string& topic) {
    std::lock_guard<std::mutex> l(m_);
    return streams_[topic];
  }

 private:
  std::mutex m_;
  std::map<std::string, Stream> streams_;
};

template <size_t N>
Values cat(const double (&a)[N], const double (&b)[N]) {
  Values v(a, a + N);
  v.insert(v.end(), b, b + N);
  return v;
}
Values cat(const std::vector<double>& a, const std::vector<double>& b) {
  Values v = a;
  v.insert(v.end(), b.begin(), b.end());
  return v;
}

constexpr int kDecimation = 25;  // bridge.test's bridge_decimation
constexpr double kWindowS = 4.0;

TEST(Bridge, EveryDecimatedTickOnEveryTopicWithTheLcmValues) {
  const kestrel_nodes::NodeSetup setup = kestrel_nodes::loadNodeSetup("bridge_test");
  ASSERT_TRUE(setup.lockstep()) << "bridge.test runs in lockstep (sim-time stamps, deterministic)";
  const double dt = setup.dt();
  const size_t rotors = setup.chain().nominal.rotorCount();
  const kestrel::Mixer mixer(setup.chain().nominal, setup.chain().nominal.minRotorThrust(),
                             setup.chain().nominal.maxRotorThrust());
  Recorder rec;
  ros::NodeHandle nh("/ardrone");
  bool imu_orientation_unknown = true, speeds_position_empty = true, names_ok = true;
  auto checkNames = [&](const sensor_msgs::JointState& m) {
    for (size_t i = 0; i < rotors; ++i)
      if (m.name.size() != rotors || m.name[i] != "rotor_" + std::to_string(i)) names_ok = false;
  };
  ros::Subscriber imu = nh.subscribe<sensor_msgs::Imu>("imu", 100000, [&](const sensor_msgs::Imu::ConstPtr& m) {
    if (m->orientation_covariance[0] != -1.0) imu_orientation_unknown = false;
    rec.ros("imu", m->header.stamp,
            {m->angular_velocity.x, m->angular_velocity.y, m->angular_velocity.z, m->linear_acceleration.x,
             m->linear_acceleration.y, m->linear_acceleration.z});
  });
  ros::Subscriber speeds =
      nh.subscribe<sensor_msgs::JointState>("rotor_speeds/measured", 100000, [&](const sensor_msgs::JointState::ConstPtr& m) {
        if (!m->position.empty() || !m->effort.empty()) speeds_position_empty = false;
        checkNames(*m);
        rec.ros("rotor_speeds/measured", m->header.stamp, m->velocity);
      });
  ros::Subscriber commands =
      nh.subscribe<sensor_msgs::JointState>("motor_commands", 100000, [&](const sensor_msgs::JointState::ConstPtr& m) {
        checkNames(*m);
        rec.ros("motor_commands", m->header.stamp, cat(m->effort, m->velocity));
      });
  ros::Subscriber wrench =
      nh.subscribe<geometry_msgs::WrenchStamped>("wrench_setpoint", 100000, [&](const geometry_msgs::WrenchStamped::ConstPtr& m) {
        const auto& w = m->wrench;
        rec.ros("wrench_setpoint", m->header.stamp, {w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z});
      });

  // The LCM side, on a thread of its own for the whole window.
  kestrel_nodes::LcmBus bus(setup.links(), setup.vehicle());
  std::map<int64_t, double> thrust_sums;  // tick -> sum of the rotor thrust setpoints
  bus.subscribe<kestrel_lcm::imu_t>("imu", [&](const kestrel_lcm::imu_t& m) {
    if (m.tick % kDecimation == 0) rec.lcm("imu", m.tick, m.t, cat(m.gyro, m.specific_force));
  });
  bus.subscribe<kestrel_lcm::rotor_feedback_t>("rotor_feedback", [&](const kestrel_lcm::rotor_feedback_t& m) {
    if (m.tick % kDecimation == 0) rec.lcm("rotor_speeds/measured", m.tick, m.t, m.speed);
  });
  bus.subscribe<kestrel_lcm::motor_command_t>("motor_command", [&](const kestrel_lcm::motor_command_t& m) {
    if (m.tick % kDecimation == 0) rec.lcm("motor_commands", m.tick, m.t, cat(m.command, m.speed_setpoint));
  });
  bus.subscribe<kestrel_lcm::rotor_thrust_setpoint_t>("rotor_thrust_setpoint", [&](const kestrel_lcm::rotor_thrust_setpoint_t& m) {
    if (m.tick % kDecimation != 0) return;
    const Eigen::VectorXd thrust = Eigen::Map<const Eigen::VectorXd>(m.thrust.data(), m.n);
    const Eigen::Vector4d w = mixer.allocationMatrix() * thrust;
    rec.lcm("wrench_setpoint", m.tick, m.t, {0.0, 0.0, w[0], w[1], w[2], w[3]});
    thrust_sums[m.tick] = thrust.sum();
  });
  std::atomic<bool> stop{false};
  std::atomic<int64_t> latest{-1};
  bus.subscribe<kestrel_lcm::imu_t>("imu", [&](const kestrel_lcm::imu_t& m) { latest = std::max<int64_t>(latest, m.tick); });
  std::thread lcm_thread([&] {
    while (!stop) bus.poll(10);
  });

  FlightClient c;
  Diagnostics diag(nh);
  ASSERT_TRUE(c.waitFor([&] { return c.haveStatus(); }, 30.0)) << "no flight status: the chain is not up";
  ASSERT_TRUE(c.trigger("takeoff").success);
  ASSERT_TRUE(c.waitSim(kWindowS)) << "the chain stopped in the window";

  // Diagnostics of a lockstep flight where nothing goes wrong: each of the
  // five loops at OK with its loop rate; the three watchdogs armed (their
  // streams have started); the bridge's per-link rates.
  ros::WallDuration(2.2).sleep();  // two statuses of this stretch of the flight: rates over a full interval
  for (const char* n : {"simulator", "esc", "attitude_controller", "predictor", "position_controller", "bridge"}) {
    EXPECT_EQ(diag.level(n), diagnostic_msgs::DiagnosticStatus::OK) << n << ": level of a clean flight";
    if (std::string(n) != "bridge")
      EXPECT_GT(std::atof(diag.text(n, "loop_rate_hz").c_str()), 0.0) << n << ": loop_rate_hz '" << diag.text(n, "loop_rate_hz") << "'";
  }
  for (const char* n : {"simulator", "esc", "attitude_controller"})
    EXPECT_EQ(diag.text(n, "watchdog"), "armed") << n << ": watchdog state in flight";
  EXPECT_EQ(diag.text("predictor", "watchdog"), "") << "the predictor has no watchdog";
  EXPECT_GT(std::atof(diag.text("bridge", "in_imu_per_s").c_str()), 0.0) << "bridge in_imu_per_s '" << diag.text("bridge", "in_imu_per_s") << "'";
  EXPECT_GT(std::atof(diag.text("bridge", "out_ros_imu_per_s").c_str()), 0.0)
      << "bridge out_ros_imu_per_s '" << diag.text("bridge", "out_ros_imu_per_s") << "'";
  EXPECT_GT(std::atof(diag.text("esc", "out_motor_command_per_s").c_str()), 0.0)
      << "esc out_motor_command_per_s '" << diag.text("esc", "out_motor_command_per_s") << "'";

  // A non-finite IMU message for a decimated tick ahead: the bridge must
  // refuse it (as the loop nodes do), so no ROS message of that tick carries it.
  const kestrel_nodes::LcmCodec codec(rotors);
  kestrel_lcm::imu_t bad{};
  const int64_t bad_tick = (latest / kDecimation + 10000) * kDecimation;
  codec.encode(kestrel_nodes::TickStamp{bad_tick, bad_tick * dt, 0}, kestrel_nodes::ImuMessage{}, bad);
  bad.gyro[1] = std::numeric_limits<double>::quiet_NaN();
  bus.publish("imu", bad);
  ros::WallDuration(3.0).sleep();  // the ROS side catches up; two more 1 Hz diagnostics
  stop = true;
  lcm_thread.join();
  imu.shutdown();
  speeds.shutdown();
  commands.shutdown();
  wrench.shutdown();

  EXPECT_TRUE(imu_orientation_unknown) << "imu: orientation_covariance[0] is not -1 (orientation unknown)";
  EXPECT_TRUE(speeds_position_empty) << "rotor_speeds/measured: position and effort must be empty";
  EXPECT_TRUE(names_ok) << "joint names must be rotor_0..rotor_" << rotors - 1;
  for (const char* topic : {"imu", "rotor_speeds/measured", "motor_commands", "wrench_setpoint"}) {
    const Stream s = rec.get(topic);
    ASSERT_GE(s.ros.size(), static_cast<size_t>(kWindowS / (dt * kDecimation))) << topic << ": fewer messages than "
                                                                                 << kWindowS << " s of sim time holds";
    size_t matched = 0;
    int64_t prev = -1;
    for (const auto& sample : s.ros) {
      const double ticks = sample.first / dt;
      const int64_t k = std::llround(ticks);
      ASSERT_NEAR(ticks, static_cast<double>(k), 1e-6) << topic << ": stamp " << sample.first << " is not on a tick";
      EXPECT_EQ(k % kDecimation, 0) << topic << ": tick " << k << " is not a multiple of the decimation " << kDecimation;
      if (prev >= 0) EXPECT_EQ(k - prev, kDecimation) << topic << ": after tick " << prev << " came tick " << k;
      prev = k;
      for (double v : sample.second) EXPECT_TRUE(std::isfinite(v)) << topic << ": non-finite value at tick " << k;
      auto it = s.lcm.find(k);
      if (it == s.lcm.end()) continue;
      ++matched;
      EXPECT_NEAR(sample.first, it->second.first, 1e-9) << topic << ": stamp of tick " << k << " vs the message's t";
      ASSERT_EQ(sample.second.size(), it->second.second.size()) << topic << ": values of tick " << k;
      for (size_t i = 0; i < sample.second.size(); ++i)
        EXPECT_EQ(sample.second[i], it->second.second[i]) << topic << " tick " << k << " value " << i << ": ROS vs LCM";
    }
    EXPECT_GE(matched, static_cast<size_t>(kWindowS / (dt * kDecimation)))
        << topic << ": ROS messages matched to an LCM message of their tick";
    EXPECT_LT(prev, bad_tick) << topic << ": the refused tick " << bad_tick << " (or later) was republished";
    std::printf("%s: %zu messages, %zu compared with LCM, ticks %lld apart\n", topic, s.ros.size(), matched,
                static_cast<long long>(kDecimation));
  }
  // The wrench's collective is the sum of the rotor thrusts (every rotor
  // thrusts along body z): the mixer's matrix is checked, not only copied.
  const Stream w = rec.get("wrench_setpoint");
  ASSERT_FALSE(w.lcm.empty());
  for (const auto& tick : w.lcm)
    EXPECT_NEAR(tick.second.second[2], thrust_sums.at(tick.first), 1e-9) << "collective at tick " << tick.first;
  EXPECT_GE(diag.value("bridge", "refused_imu_not_finite"), 1) << "the bridge did not count the NaN IMU message";
  EXPECT_GT(diag.value("bridge", "in_imu"), static_cast<int64_t>(kWindowS / dt)) << "bridge: IMU messages taken";
  EXPECT_GE(diag.value("bridge", "out_ros_imu"), static_cast<int64_t>(kWindowS / (dt * kDecimation)));
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "bridge_test", [] { return ReportJson::object(); }); }
