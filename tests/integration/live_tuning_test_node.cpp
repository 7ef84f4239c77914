// Live tuning in flight (dynamic_reconfigure, docs/tuning.md), lockstep:
//  - the position controller's servers start with the YAML's values;
//  - a lateral 0.5 m go-to step is flown with the shipped natural frequency
//    (2.2 rad/s) and again after natural_frequency_x is set to 1.1 rad/s in
//    hover: the 10-90 % rise time of a second-order step scales with 1 / wn,
//    so it must come out about twice as long (1.5 .. 2.5x: the loop's
//    latency and the attitude response add a lag that does not scale);
//  - the change itself, made in hover, moves the vehicle by less than 1 cm
//    over the next 2 s: at the hover point the error the gain multiplies is
//    well under a millimetre, so the command cannot step (0.1 mm measured;
//    the bound leaves room for a noisier scenario, and is 5x tighter than
//    law_switch's 5 cm for a whole law taking over);
//  - out of range (80 > 50 rad/s, the YAML's limit) and NaN are refused:
//    the service returns the old value, which stays in force;
//  - the attitude law's and the predictor's servers alike (a refused
//    request, an accepted one, no jump), and predictor/set_compensation
//    goes through the predictor's server.
#include <dynamic_reconfigure/Reconfigure.h>
#include <rosgraph_msgs/Log.h>
#include <std_srvs/SetBool.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "flight_client.hpp"

namespace {

FlightClient* client = nullptr;

class LiveTuning : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { client = new FlightClient(); }
};

dynamic_reconfigure::Config reconfigure(const std::string& node, const std::vector<std::pair<std::string, double>>& doubles,
                                        const std::vector<std::pair<std::string, bool>>& bools = {}) {
  dynamic_reconfigure::Reconfigure srv;
  for (const auto& d : doubles) {
    dynamic_reconfigure::DoubleParameter p;
    p.name = d.first;
    p.value = d.second;
    srv.request.config.doubles.push_back(p);
  }
  for (const auto& b : bools) {
    dynamic_reconfigure::BoolParameter p;
    p.name = b.first;
    p.value = b.second;
    srv.request.config.bools.push_back(p);
  }
  client->callService(node + "/set_parameters", srv);
  return srv.response.config;
}

double number(const dynamic_reconfigure::Config& c, const std::string& name) {
  for (const auto& d : c.doubles)
    if (d.name == name) return d.value;
  ADD_FAILURE() << "no parameter " << name << " in the returned config";
  return std::nan("");
}
bool flag(const dynamic_reconfigure::Config& c, const std::string& name) {
  for (const auto& b : c.bools)
    if (b.name == name) return b.value;
  ADD_FAILURE() << "no parameter " << name << " in the returned config";
  return false;
}

// The dynparam command line, as a user types it (docs/tuning.md): its exit status.
int dynparam(const std::string& args) {
  const std::string cmd = "rosrun dynamic_reconfigure dynparam " + args + " > /dev/null 2>&1";
  return std::system(cmd.c_str());
}

// What the nodes log (/rosout, as rosconsole sends it): the refusals name the field and its limit there.
struct LogWatch {
  std::mutex m;
  std::vector<std::string> lines;
  ros::Subscriber sub;
  LogWatch() {
    sub = client->nh().subscribe<rosgraph_msgs::Log>("/rosout", 1000, [this](const rosgraph_msgs::Log::ConstPtr& l) {
      std::lock_guard<std::mutex> g(m);
      lines.push_back(l->name + ": " + l->msg);
    });
  }
  std::string last(size_t n) {
    std::lock_guard<std::mutex> g(m);
    std::string out;
    for (size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i) out += "\n  " + lines[i];
    return out;
  }
  bool saw(const std::string& part) {
    std::lock_guard<std::mutex> g(m);
    for (const auto& l : lines)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
};

// 10-90 % rise time [s] of the step from x0 to x1 along x in the samples since t0 (NaN if not reached).
double riseTime(double t0, double x0, double x1) {
  double t10 = std::nan(""), t90 = std::nan("");
  for (const auto& s : client->samplesSince(t0)) {
    const double f = (s.position.x() - x0) / (x1 - x0);
    if (std::isnan(t10) && f >= 0.1) t10 = s.t;
    if (std::isnan(t90) && f >= 0.9) t90 = s.t;
  }
  return t90 - t10;
}

double stepRiseTime() {
  const double t0 = ros::Time::now().toSec();
  const auto r = client->goTo(0.5, 0.0, 1.0);
  EXPECT_TRUE(r.accepted) << r.message;
  EXPECT_TRUE(client->waitSim(6.0));
  const double rise = riseTime(t0, 0.0, 0.5);
  EXPECT_TRUE(client->goTo(0.0, 0.0, 1.0).accepted);
  EXPECT_TRUE(client->waitSim(6.0));
  return rise;
}

// The largest distance from where the vehicle was at the change over the
// next `seconds` of sim time [m].
double deviationAfter(const std::function<void()>& change, double seconds) {
  const double t0 = ros::Time::now().toSec();
  const Eigen::Vector3d at = client->position();
  change();
  EXPECT_TRUE(client->waitSim(seconds));
  return kestrel::maxDeviation(client->samplesSince(t0), at);
}

TEST_F(LiveTuning, GainsChangeInFlightWithinTheYamlLimits) {
  ASSERT_TRUE(client->waitFor([] { return client->haveStatus(); }, 30.0)) << "no status";
  ASSERT_TRUE(client->trigger("takeoff").success);
  ASSERT_TRUE(client->waitState("flying", 15.0)) << "got " << client->state();
  ASSERT_TRUE(client->waitSim(3.0));

  // The servers start with the YAML's values (config/controllers/ardrone.yaml).
  const dynamic_reconfigure::Config start = reconfigure("position_controller", {});
  EXPECT_EQ(number(start, "natural_frequency_x"), 2.2);
  EXPECT_EQ(number(start, "disturbance_time_constant"), 0.4);
  EXPECT_TRUE(flag(start, "disturbance_compensation"));

  const double rise_shipped = stepRiseTime();

  // In hover: natural_frequency_x 2.2 -> 1.1 with the dynparam command.
  LogWatch log;
  dynamic_reconfigure::Config got;
  int status = -1;
  const double jump = deviationAfter(
      [&] { status = dynparam("set " + client->nh().getNamespace() + "/position_controller natural_frequency_x 1.1"); }, 2.0);
  EXPECT_EQ(status, 0) << "rosrun dynamic_reconfigure dynparam set ... natural_frequency_x 1.1";
  got = reconfigure("position_controller", {});
  EXPECT_EQ(number(got, "natural_frequency_x"), 1.1) << "expected the dynparam request accepted";
  std::printf("position change in hover: max deviation %.4f m\n", jump);
  EXPECT_LT(jump, 0.01) << "max |p - p(change)| over 2 s after natural_frequency_x 2.2 -> 1.1 [m]";

  const double rise_soft = stepRiseTime();
  std::printf("0.5 m step 10-90 %% rise time: %.3f s at 2.2 rad/s, %.3f s at 1.1 rad/s (ratio %.2f)\n", rise_shipped,
              rise_soft, rise_soft / rise_shipped);
  ASSERT_TRUE(std::isfinite(rise_shipped) && std::isfinite(rise_soft)) << "a step did not reach 90 %";
  EXPECT_GT(rise_soft / rise_shipped, 1.5) << "expected about 2x slower at half the natural frequency";
  EXPECT_LT(rise_soft / rise_shipped, 2.5) << "expected about 2x slower at half the natural frequency";

  // Out of the YAML's range [0.05, 50], and NaN: refused, the old value stays.
  // With dynparam the node's log says why, naming the field and its limit.
  dynparam("set " + client->nh().getNamespace() + "/position_controller natural_frequency_x 80");
  const std::string why = "natural_frequency.x: must be in [0.05, 50] (got 80)";
  EXPECT_TRUE(client->waitFor([&] { return log.saw(why); }, 30.0))
      << "expected the node to log the refusal '" << why << "'; the last lines logged:" << log.last(8);
  EXPECT_EQ(number(reconfigure("position_controller", {}), "natural_frequency_x"), 1.1)
      << "80 through dynparam: expected the old value kept";
  got = reconfigure("position_controller", {{"natural_frequency_x", 80.0}});
  EXPECT_EQ(number(got, "natural_frequency_x"), 1.1) << "80 is outside [0.05, 50]: expected the old value back";
  got = reconfigure("position_controller", {{"natural_frequency_x", std::nan("")}});
  EXPECT_EQ(number(got, "natural_frequency_x"), 1.1) << "NaN: expected the old value back";
  got = reconfigure("position_controller", {{"damping_y", 0.05}});  // below 0.1
  EXPECT_EQ(number(got, "damping_y"), 0.9);
  EXPECT_EQ(number(reconfigure("position_controller", {}), "natural_frequency_x"), 1.1) << "the server keeps the old value";
  // ... and in force: the step is still the slow one.
  const double rise_after_refusal = stepRiseTime();
  EXPECT_NEAR(rise_after_refusal, rise_soft, 0.1 * rise_soft) << "expected the 1.1 rad/s step after the refusals";
  EXPECT_EQ(client->state(), "flying");

  // Back to the shipped gain, a switch off and on.
  got = reconfigure("position_controller", {{"natural_frequency_x", 2.2}}, {{"disturbance_compensation", false}});
  EXPECT_EQ(number(got, "natural_frequency_x"), 2.2);
  EXPECT_FALSE(flag(got, "disturbance_compensation"));
  ASSERT_TRUE(client->waitSim(1.0));
  EXPECT_TRUE(flag(reconfigure("position_controller", {}, {{"disturbance_compensation", true}}), "disturbance_compensation"));

  // The attitude law (quaternion_pd flies): 250 > 200 refused, 14 accepted, no jump.
  got = reconfigure("attitude_controller", {{"quaternion_pd_natural_frequency_roll", 250.0}});
  EXPECT_EQ(number(got, "quaternion_pd_natural_frequency_roll"), 18.0) << "250 is outside [0.1, 200]";
  const double attitude_jump = deviationAfter(
      [&] { got = reconfigure("attitude_controller", {{"quaternion_pd_natural_frequency_roll", 14.0}}); }, 2.0);
  EXPECT_EQ(number(got, "quaternion_pd_natural_frequency_roll"), 14.0);
  std::printf("attitude change in hover: max deviation %.4f m\n", attitude_jump);
  EXPECT_LT(attitude_jump, 0.01) << "max |p - p(change)| over 2 s after quaternion_pd roll 18 -> 14 rad/s [m]";

  // The predictor (gains: kalman): alpha is derived, so writing it is
  // refused; compensation off and on, the second through set_compensation.
  const dynamic_reconfigure::Config pred = reconfigure("predictor", {});
  const double alpha = number(pred, "alpha");
  EXPECT_GT(alpha, 0.0);
  got = reconfigure("predictor", {{"alpha", 0.3}});
  EXPECT_EQ(number(got, "alpha"), alpha) << "alpha is derived with gains: kalman";
  got = reconfigure("predictor", {{"max_horizon_s", -1.0}});
  EXPECT_EQ(number(got, "max_horizon_s"), 0.5);
  const double off_jump = deviationAfter([&] { got = reconfigure("predictor", {}, {{"compensate", false}}); }, 1.0);
  EXPECT_FALSE(flag(got, "compensate"));
  std_srvs::SetBool on;
  on.request.data = true;
  ASSERT_TRUE(client->callService("predictor/set_compensation", on));
  EXPECT_TRUE(on.response.success) << on.response.message;
  EXPECT_TRUE(flag(reconfigure("predictor", {}), "compensate")) << "set_compensation goes through the same server";
  std::printf("compensation off in hover: max deviation %.4f m\n", off_jump);
  EXPECT_LT(off_jump, 0.02) << "hovering, the prediction and the filtered state nearly agree [m]";
  ASSERT_TRUE(client->waitSim(1.0));
  EXPECT_EQ(client->state(), "flying");
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "live_tuning_test"); }
