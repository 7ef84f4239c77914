// Fault injection at the LCM door (issue 15: a valid-fingerprint message
// with a negative rotor count killed the simulator or the ESC with
// std::length_error; NaN on imu, mocap or state_estimate dropped the
// vehicle). While the vehicle hovers at 1 m in lockstep, the test sends on
// every link: random bytes, a message of the link's type with a NaN, and
// for the per-rotor types one whose rotor count says -1 (the right size
// otherwise) and one for 3 rotors, each for a tick two ahead of the chain's
// (accepted, it would be flown). Each receiver refuses every one of them
// and counts it by link and reason (its /diagnostics), all five nodes keep
// publishing their diagnostics, and the hover does not move.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <vector>

#include "diagnostics_client.hpp"
#include "flight_client.hpp"
#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/node_setup.hpp"

namespace {

using Bytes = std::vector<uint8_t>;

template <typename Lcm>
Bytes bytesOf(const Lcm& m) {
  Bytes b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}


struct Injection {
  std::string link;
  std::string node;    // the receiver whose counters must show it
  std::string reason;  // refused_<link>_<reason>
  Bytes bytes;
};

void setBigEndian(Bytes& b, size_t at, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (size_t i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(u >> (24 - 8 * i));
}

// For tick `tick` (a tick the chain is about to compute: accepted, any of
// them would be flown).
std::vector<Injection> injections(const kestrel_nodes::LcmCodec& codec, int64_t tick, std::mt19937& rng) {
  using kestrel_nodes::TickStamp;
  const TickStamp st{tick, 0.001 * static_cast<double>(tick), kestrel_nodes::monotonicNs(), 0};
  const double nan = std::nan("");
  std::vector<Injection> out;
  auto junk = [&rng] {
    Bytes b(57);
    for (auto& x : b) x = static_cast<uint8_t>(rng());
    return b;
  };
  const std::map<std::string, std::string> receiver = {
      {"imu", "attitude_controller"},       {"mocap", "predictor"},
      {"rotor_feedback", "esc"},            {"state_estimate", "position_controller"},
      {"attitude_setpoint", "attitude_controller"}, {"rotor_thrust_setpoint", "esc"},
      {"motor_command", "simulator"}};
  for (const auto& [link, node] : receiver) out.push_back({link, node, "size", junk()});

  kestrel_lcm::imu_t imu{};
  codec.encode(st, kestrel_nodes::ImuMessage{}, imu);
  imu.gyro[0] = nan;
  out.push_back({"imu", "attitude_controller", "not_finite", bytesOf(imu)});
  kestrel_lcm::mocap_t mocap{};
  codec.encode(st, kestrel_nodes::MocapMessage{kestrel::PoseMeasurement{}}, mocap);
  mocap.position[2] = nan;
  out.push_back({"mocap", "predictor", "not_finite", bytesOf(mocap)});
  kestrel_lcm::state_estimate_t est{};
  kestrel::StateEstimate e;
  e.valid = true;
  codec.encode(st, e, est);
  est.velocity[1] = nan;
  out.push_back({"state_estimate", "position_controller", "not_finite", bytesOf(est)});
  kestrel_lcm::attitude_setpoint_t sp{};
  codec.encode(st, kestrel::AttitudeSetpoint{}, sp);
  sp.thrust = nan;
  out.push_back({"attitude_setpoint", "attitude_controller", "not_finite", bytesOf(sp)});

  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(codec.rotors()));
  const Eigen::VectorXd three = Eigen::VectorXd::Ones(3);
  kestrel_lcm::rotor_feedback_t fb{};
  codec.encode(st, kestrel_nodes::RotorFeedback{ones, ones}, fb);
  kestrel_lcm::motor_command_t mc{};
  codec.encode(st, kestrel_nodes::MotorCommand{ones, ones}, mc);
  kestrel_lcm::rotor_thrust_setpoint_t th{};
  kestrel::RotorThrustSetpoint ts;
  ts.thrust = ones;
  codec.encode(st, ts, th);
  auto counted = [&](const std::string& link, const std::string& node, Bytes good, int at, Bytes short_one) {
    Bytes negative = good;
    setBigEndian(negative, static_cast<size_t>(at), -1);
    out.push_back({link, node, "count", negative});
    out.push_back({link, node, "size", std::move(short_one)});
  };
  counted("rotor_feedback", "esc", bytesOf(fb), codec.shape<kestrel_lcm::rotor_feedback_t>().count_offset, [&] {
    kestrel_lcm::rotor_feedback_t m{};
    codec.encode(st, kestrel_nodes::RotorFeedback{three, three}, m);
    return bytesOf(m);
  }());
  counted("motor_command", "simulator", bytesOf(mc), codec.shape<kestrel_lcm::motor_command_t>().count_offset, [&] {
    kestrel_lcm::motor_command_t m{};
    codec.encode(st, kestrel_nodes::MotorCommand{three, three}, m);
    return bytesOf(m);
  }());
  counted("rotor_thrust_setpoint", "esc", bytesOf(th), codec.shape<kestrel_lcm::rotor_thrust_setpoint_t>().count_offset, [&] {
    kestrel_lcm::rotor_thrust_setpoint_t m{};
    kestrel::RotorThrustSetpoint t3;
    t3.thrust = three;
    codec.encode(st, t3, m);
    return bytesOf(m);
  }());
  fb.speed[1] = nan;
  out.push_back({"rotor_feedback", "esc", "not_finite", bytesOf(fb)});
  mc.command[3] = nan;
  out.push_back({"motor_command", "simulator", "not_finite", bytesOf(mc)});
  th.thrust[0] = nan;
  out.push_back({"rotor_thrust_setpoint", "esc", "not_finite", bytesOf(th)});
  return out;
}

const char* const kNodes[] = {"simulator", "esc", "attitude_controller", "predictor", "position_controller"};

}  // namespace

TEST(Refusal, MalformedAndNonFiniteMessagesOnEveryLinkAreRefusedCountedAndSurvived) {
  FlightClient c;
  ros::NodeHandle nh;
  Diagnostics diag(nh);
  ASSERT_TRUE(c.waitFor([&] { return c.haveStatus(); }, 30.0));
  ASSERT_TRUE(c.trigger("takeoff").success);
  ASSERT_TRUE(c.waitState("flying", 15.0)) << "got " << c.state();
  ASSERT_TRUE(c.waitSim(2.0));
  const Eigen::Vector3d before = c.position();

  const kestrel_nodes::NodeSetup setup = kestrel_nodes::loadNodeSetup("refusal_test");
  const kestrel_nodes::LcmCodec codec(setup.chain().truth.rotorCount());
  // The chain's tick, from its IMU messages: each round is for a tick just ahead.
  kestrel_nodes::LcmBus bus(setup.links(), setup.vehicle());
  int64_t latest = -1;
  bus.subscribe<kestrel_lcm::imu_t>("imu", [&latest](const kestrel_lcm::imu_t& m) { latest = std::max(latest, m.tick); });
  std::mt19937 rng(7);
  std::map<std::string, std::unique_ptr<lcm::LCM>> lcms;
  std::map<std::string, int64_t> expected;  // node/refused_<link>_<reason> -> count sent
  for (int round = 0; round < 20; ++round) {
    for (int i = 0; i < 50 && (bus.poll(2) > 0 || latest < 0); ++i) {
    }
    ASSERT_GE(latest, 0) << "no IMU message seen: the chain is not running";
    for (const Injection& i : injections(codec, latest + 2, rng)) {
      const auto& link = setup.links().at(i.link);
      auto& l = lcms[link.url];
      if (!l) l = std::make_unique<lcm::LCM>(link.url);
      ASSERT_TRUE(l->good()) << link.url;
      l->publish(kestrel_config::channelName(setup.vehicle(), link), i.bytes.data(), static_cast<unsigned>(i.bytes.size()));
      if (i.link == "attitude_setpoint") ++expected["predictor/refused_attitude_setpoint_" + i.reason];
      ++expected[i.node + "/refused_" + i.link + "_" + i.reason];
    }
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(c.waitSim(3.0)) << "the chain stopped after the injection";
  std::map<std::string, int64_t> seen_before;
  for (const char* n : kNodes) seen_before[n] = diag.updates(n);
  ros::WallDuration(2.5).sleep();  // two more 1 Hz diagnostics from each node
  for (const char* n : kNodes)
    EXPECT_GE(diag.updates(n), seen_before[n] + 2) << n << " stopped publishing its diagnostics: not alive";
  for (const auto& [key, sent] : expected) {
    const std::string node = key.substr(0, key.find('/'));
    const std::string counter = key.substr(key.find('/') + 1);
    EXPECT_EQ(diag.value(node, counter), sent) << node << ": " << counter << " (messages sent that it must refuse)";
  }
  EXPECT_EQ(c.state(), "flying");
  EXPECT_LT((c.position() - before).norm(), 0.02) << "the hover moved [m] at " << c.position().transpose();
  EXPECT_NEAR(c.position().z(), 1.0, 0.05);
}

int main(int argc, char** argv) { return runRosTests(argc, argv, "refusal_test"); }
