// Realtime mode, while the demo mission flies: the 1 kHz channels (IMU,
// per-rotor thrust setpoint, motor command) measured from the LCM side.
// Every tick must appear exactly once on each channel, and the chain must
// never run ahead of the wall clock (arrival rate over the window at most
// 1000 Hz + 1 %). How close to 1000 Hz it stays is the host's: a stall of
// more than ~max_catch_up_ms moves the schedule (docs/realtime.md), so the
// rate itself is a figure of scripts/bench (skeleton key), not a bound here.
// ~report_file: figures as JSON.
#include <fstream>
#include <map>
#include <set>

#include "flight_client.hpp"
#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_lcm/motor_command_t.hpp"
#include "kestrel_lcm/rotor_thrust_setpoint_t.hpp"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/node_setup.hpp"

namespace {

struct ChannelStats {
  std::set<int64_t> ticks;
  long messages{0};
  ros::WallTime first, last;
  void add(int64_t tick) {
    const ros::WallTime now = ros::WallTime::now();
    if (messages == 0) first = now;
    last = now;
    ++messages;
    ticks.insert(tick);
  }
  double rate() const { return messages > 1 ? (messages - 1) / (last - first).toSec() : 0.0; }
};

std::map<std::string, ChannelStats> stats;

TEST(Rates, FastChannelsAt1kHzWhileFlying) {
  FlightClient c;
  ASSERT_TRUE(c.waitFor([&] { return c.state() == "flying"; }, 30.0)) << "demo never reached flying";
  const kestrel_nodes::NodeSetup setup = kestrel_nodes::loadNodeSetup("rates_test");
  ASSERT_FALSE(setup.lockstep()) << "rates are measured in realtime mode";
  kestrel_nodes::LcmBus bus(setup.links(), setup.vehicle());
  bus.subscribe<kestrel_lcm::imu_t>("imu", [](const auto& m) { stats["imu"].add(m.tick); });
  bus.subscribe<kestrel_lcm::rotor_thrust_setpoint_t>("rotor_thrust_setpoint",
                                                      [](const auto& m) { stats["rotor_thrust_setpoint"].add(m.tick); });
  bus.subscribe<kestrel_lcm::motor_command_t>("motor_command", [](const auto& m) { stats["motor_command"].add(m.tick); });
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(5.0);
  while (ros::WallTime::now() < end) bus.poll(10);
  for (const char* ch : {"imu", "rotor_thrust_setpoint", "motor_command"}) {
    const ChannelStats& s = stats[ch];
    ASSERT_GT(s.messages, 1000) << ch << ": too few messages";
    const int64_t span = *s.ticks.rbegin() - *s.ticks.begin() + 1;
    EXPECT_EQ(static_cast<int64_t>(s.ticks.size()), span) << ch << ": ticks missing in the window";
    EXPECT_EQ(s.messages, static_cast<long>(s.ticks.size())) << ch << ": duplicated ticks";
    EXPECT_LE(s.rate(), 1010.0) << ch << ": arrival rate [Hz], faster than the wall clock";
    std::printf("%s: %ld messages, %.2f Hz\n", ch, s.messages, s.rate());
  }
}

}  // namespace

int main(int argc, char** argv) {
  return runRosTests(argc, argv, "rates_test", [] {
    ReportJson j = ReportJson::object();
    for (const auto& kv : stats) j[kv.first + "_hz"] = kv.second.rate();
    return j;
  });
}
