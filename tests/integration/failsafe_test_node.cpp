// One failsafe of docs/safety.md, "Links and nodes going quiet", in
// lockstep: the chain hovers at 1 m, failure injection (kestrel/
// inject_link_loss, set by the .test file) drops one link for ~loss_s from
// sim t = ~loss_from_s, and the documented action must happen, within its
// bounds, and the hover come back:
//   ~expect esc_descend    the ESC's watchdog trips (descend) and releases
//           setpoint_loss  the attitude loop's setpoint-loss descent: the
//                          vehicle sinks while the link is gone
//           hold           nothing acts (the simulator holds the last motor
//                          command, within its timeout): the hover holds
// Always: the receiver dropped exactly loss_s / dt messages, every node is
// alive, the vehicle never touches the ground, stays in the fence, and is
// back within 5 cm of 1 m 4 s after the loss ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "diagnostics_client.hpp"
#include "flight_client.hpp"

namespace {

const char* kNodes[] = {"simulator", "esc", "attitude_controller", "predictor", "position_controller"};

struct Params {
  double loss_from_s{8.0}, loss_s{1.0};
  std::string expect, receiver, link;
};

Params params() {
  ros::NodeHandle pnh("~");
  Params p;
  pnh.getParam("loss_from_s", p.loss_from_s);
  pnh.getParam("loss_s", p.loss_s);
  pnh.getParam("expect", p.expect);
  pnh.getParam("receiver", p.receiver);
  pnh.getParam("link", p.link);
  return p;
}

}  // namespace

TEST(Failsafe, TheDocumentedActionThenTheHoverAgain) {
  const Params p = params();
  ASSERT_TRUE(p.expect == "esc_descend" || p.expect == "setpoint_loss" || p.expect == "hold") << "~expect: " << p.expect;
  FlightClient client;
  Diagnostics diag(client.nh());
  ASSERT_TRUE(client.waitFor([&] { return client.haveStatus(); }, 30.0)) << "no status from position_controller";
  ASSERT_TRUE(client.trigger("takeoff").success) << "takeoff refused";
  ASSERT_TRUE(client.waitState("flying", 20.0)) << "takeoff did not end in flying";
  const double before = p.loss_from_s - 1.0;
  ASSERT_LT(ros::Time::now().toSec(), before) << "the hover must be up before the loss";
  ASSERT_TRUE(client.waitFor([&] { return ros::Time::now().toSec() >= before; }, 30.0));
  const double t0 = ros::Time::now().toSec();
  const double end = p.loss_from_s + p.loss_s;
  ASSERT_TRUE(client.waitFor([&] { return ros::Time::now().toSec() >= end + 4.0; }, 60.0));
  // The counters below are the whole flight's, read from a diagnostics
  // message of each node sent after this point (1 Hz of wall time, however
  // fast lockstep runs).
  std::map<std::string, int64_t> updates_after;
  for (const char* n : kNodes) updates_after[n] = diag.updates(n);
  const ros::WallTime wall_end = ros::WallTime::now() + ros::WallDuration(20.0);
  auto all_fresh = [&] {
    for (const char* n : kNodes)
      if (diag.updates(n) <= updates_after[n]) return false;
    return true;
  };
  while (!all_fresh() && ros::WallTime::now() < wall_end) ros::WallDuration(0.05).sleep();

  const auto samples = client.samplesSince(t0);
  ASSERT_GT(samples.size(), 100u) << "ground truth samples";
  double z_min = 1e9, z_at_end = 1.0, xy_max = 0.0, z_final = 0.0;
  bool in_fence = true;
  for (const auto& s : samples) {
    z_min = std::min(z_min, s.position.z());
    xy_max = std::max(xy_max, s.position.head<2>().norm());
    if (s.t <= end) z_at_end = s.position.z();
    if (s.t <= end + 4.0) z_final = s.position.z();
    in_fence = in_fence && std::abs(s.position.x()) < 10.0 && std::abs(s.position.y()) < 10.0 && s.position.z() < 5.0;
  }
  EXPECT_GT(z_min, 0.3) << "lowest height during and after the loss [m] (no ground contact)";
  EXPECT_TRUE(in_fence);
  EXPECT_LT(xy_max, 0.3) << "horizontal excursion from the hover point [m]";
  EXPECT_NEAR(z_final, 1.0, 0.05) << "height 4 s after the loss ended [m]: the hover is back";
  for (const char* n : kNodes)
    EXPECT_GT(diag.updates(n), updates_after[n]) << n << " published no diagnostics after the loss: not alive";
  const int64_t want = std::lround(p.loss_s / 0.001);
  EXPECT_EQ(diag.value(p.receiver, "injected_loss_" + p.link), want)
      << p.receiver << " dropped this many '" << p.link << "' messages (loss_s / dt)";
  // Over the whole flight (a lockstep hover trips neither on its own).
  const int64_t trips = diag.value("esc", "watchdog_trips");
  const int64_t losses = diag.value("attitude_controller", "setpoint_loss");
  if (p.expect == "esc_descend") {
    EXPECT_EQ(trips, 1) << "ESC watchdog trips";
    EXPECT_LT(z_at_end, 0.99) << "height at the end of the loss [m]: the descend failsafe lowers the thrust";
  } else {
    EXPECT_EQ(trips, 0) << "ESC watchdog trips: its setpoints kept coming";
  }
  if (p.expect == "setpoint_loss") {
    EXPECT_EQ(losses, 1) << "attitude setpoint-loss activations";
    // Once the setpoint is 0.1 s old: towards 0.5 m/s down (speed gain 2/s,
    // blended in over 0.3 s), about 0.2 m in the 0.9 s left; never faster
    // than the descent rate.
    EXPECT_LT(z_at_end, 0.9) << "height at the end of the loss [m]: the setpoint-loss descent";
    EXPECT_GT(z_at_end, 1.0 - 0.5 * p.loss_s) << "height at the end of the loss [m]: no faster than the descent rate";
  } else {
    EXPECT_EQ(losses, 0) << "attitude setpoint-loss activations";
  }
  if (p.expect == "hold") {
    EXPECT_GT(z_min, 0.95) << "the held command keeps the hover";
    EXPECT_EQ(diag.value("simulator", "motor_command_timeout_ticks"), 0) << "within the timeout: no motor stop";
  }
}

int main(int argc, char** argv) { return runRosTests(argc, argv, "failsafe_test"); }
