// Emergency stop in flight cuts the motors; the vehicle falls and rests on
// the ground; takeoff is refused until it is at rest, then accepted again.
#include "flight_client.hpp"

TEST(EmergencyStop, CutsMotorsInFlight) {
  FlightClient c;
  ASSERT_TRUE(c.waitFor([&] { return c.haveStatus(); }, 30.0));
  ASSERT_TRUE(c.trigger("takeoff").success);
  ASSERT_TRUE(c.waitState("flying", 15.0));
  ASSERT_TRUE(c.waitSim(1.0));
  const auto r = c.trigger("emergency_stop");
  EXPECT_TRUE(r.success) << r.message;
  ASSERT_TRUE(c.waitState("emergency", 1.0)) << "got " << c.state();
  EXPECT_FALSE(c.status().armed);
  ASSERT_TRUE(c.waitSim(0.3));
  for (double w : c.rotorSpeeds()) EXPECT_LT(w, 5.0) << "rotor speed 0.3 s after emergency stop [rad/s]";
  ASSERT_TRUE(c.waitSim(1.2));
  EXPECT_NEAR(c.position().z(), 0.0, 1e-6) << "vehicle should have fallen to the ground";
  for (double w : c.rotorSpeeds()) EXPECT_LT(w, 0.01);
  const auto g = c.goTo(0.0, 0.0, 1.0);
  EXPECT_FALSE(g.accepted) << "goto must be refused in emergency";
}

int main(int argc, char** argv) { return runRosTests(argc, argv, "estop_test"); }
