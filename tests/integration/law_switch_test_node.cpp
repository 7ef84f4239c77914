// Switching the attitude law in flight (attitude/set_law): hover at 1 m,
// then every law in turn for 2 s each and back to the first; the vehicle
// must not move more than 5 cm from the hover point at any time. Unknown
// names are refused with the list of laws and change nothing.
#include <std_msgs/String.h>

#include <mutex>

#include "flight_client.hpp"
#include "kestrel/attitude/attitude_law.hpp"
#include "kestrel_msgs/SetAttitudeLaw.h"

namespace {

FlightClient* client = nullptr;

class LawSwitch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { client = new FlightClient(); }
};

kestrel_msgs::SetAttitudeLaw::Response setLaw(const std::string& law) {
  kestrel_msgs::SetAttitudeLaw srv;
  srv.request.law = law;
  client->callService("attitude/set_law", srv);
  return srv.response;
}

TEST_F(LawSwitch, EveryLawInFlightWithoutAJump) {
  std::mutex m;
  std::string active;
  ros::Subscriber sub = client->nh().subscribe<std_msgs::String>("attitude/law", 10, [&](const std_msgs::String::ConstPtr& s) {
    std::lock_guard<std::mutex> l(m);
    active = s->data;
  });
  auto activeLaw = [&] {
    std::lock_guard<std::mutex> l(m);
    return active;
  };
  ASSERT_TRUE(client->waitFor([] { return client->haveStatus(); }, 30.0)) << "no status";
  ASSERT_TRUE(client->trigger("takeoff").success);
  ASSERT_TRUE(client->waitState("flying", 15.0)) << "got " << client->state();
  ASSERT_TRUE(client->waitSim(2.0));
  ASSERT_TRUE(client->waitFor([&] { return activeLaw() == "quaternion_pd"; }, 5.0)) << "active law " << activeLaw();
  const double t0 = ros::Time::now().toSec();
  const Eigen::Vector3d hover(0.0, 0.0, 1.0);
  std::vector<std::string> order;
  for (const kestrel::AttitudeLawType t : kestrel::allAttitudeLaws())
    if (t != kestrel::AttitudeLawType::kQuaternionPd) order.push_back(kestrel::toString(t));
  order.push_back("quaternion_pd");
  for (const std::string& law : order) {
    const auto r = setLaw(law);
    ASSERT_TRUE(r.success) << law << ": " << r.message;
    EXPECT_EQ(r.active, law) << "active: the law flying after the call";
    ASSERT_TRUE(client->waitFor([&] { return activeLaw() == law; }, 2.0)) << "expected " << law << ", active "
                                                                         << activeLaw();
    ASSERT_TRUE(client->waitSim(2.0));
    const double worst = kestrel::maxDeviation(client->samplesSince(t0), hover);
    EXPECT_LT(worst, 0.05) << "after switching to " << law << ": max |p - (0,0,1)| since the first switch [m]";
  }
  const double worst = kestrel::maxDeviation(client->samplesSince(t0), hover);
  std::printf("max deviation over %zu switches: %.4f m\n", order.size(), worst);
  // An unknown law is refused, names the laws, and changes nothing.
  const auto bad = setLaw("lqr");
  EXPECT_FALSE(bad.success);
  EXPECT_NE(bad.message.find("backstepping"), std::string::npos) << bad.message;
  EXPECT_EQ(bad.active, "quaternion_pd");
  ASSERT_TRUE(client->waitSim(0.5));
  EXPECT_EQ(activeLaw(), "quaternion_pd");
  EXPECT_EQ(client->state(), "flying");
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "law_switch_test"); }
