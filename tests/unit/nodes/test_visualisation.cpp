// What rviz is given to draw (kestrel_nodes/visualisation.hpp): the thrust
// colour map, the rotor markers' colours and arrow lengths, the trail's time
// window and the plan-ahead line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kestrel_config/config.hpp"
#include "kestrel_nodes/visualisation.hpp"

namespace {

using kestrel_nodes::thrustColour;
using visualization_msgs::Marker;

kestrel::VehicleParams ardrone() { return kestrel_config::loadVehicle(std::string(KESTREL_CONFIG_DIR) + "/vehicles/ardrone.yaml"); }

void expectColour(const std::array<float, 3>& got, float r, float g, float b, const std::string& what) {
  EXPECT_NEAR(got[0], r, 1e-6) << what << ": red";
  EXPECT_NEAR(got[1], g, 1e-6) << what << ": green";
  EXPECT_NEAR(got[2], b, 1e-6) << what << ": blue";
}

TEST(ThrustColour, RunsFromIdleVioletThroughPinkToMaximumYellowAndClamps) {
  expectColour(thrustColour(0.0), 0.050f, 0.030f, 0.528f, "idle");
  expectColour(thrustColour(0.5), 0.798f, 0.280f, 0.470f, "half way");
  expectColour(thrustColour(1.0), 0.940f, 0.975f, 0.131f, "maximum");
  expectColour(thrustColour(0.125), 0.5f * (0.050f + 0.494f), 0.5f * (0.030f + 0.012f), 0.5f * (0.528f + 0.658f),
               "between the first two stops");
  expectColour(thrustColour(-3.0), 0.050f, 0.030f, 0.528f, "below idle");
  expectColour(thrustColour(7.0), 0.940f, 0.975f, 0.131f, "above maximum");
  expectColour(thrustColour(std::nan("")), 0.050f, 0.030f, 0.528f, "NaN");
}

TEST(ThrustFraction, IsZeroAtIdleAndOneAtMaximumThrust) {
  const kestrel::VehicleParams v = ardrone();
  EXPECT_NEAR(kestrel_nodes::thrustFraction(v, v.minRotorThrust()), 0.0, 1e-12);
  EXPECT_NEAR(kestrel_nodes::thrustFraction(v, v.maxRotorThrust()), 1.0, 1e-12);
  const double hover = v.mass * v.gravity / static_cast<double>(v.rotorCount());
  const double f = kestrel_nodes::thrustFraction(v, hover);
  EXPECT_GT(f, 0.2) << "hover thrust " << hover << " N between idle " << v.minRotorThrust() << " and max " << v.maxRotorThrust();
  EXPECT_LT(f, 0.8) << "hover thrust " << hover << " N between idle " << v.minRotorThrust() << " and max " << v.maxRotorThrust();
}

TEST(RotorMarkers, ADiscColouredByThrustAndAnArrowAsLongAsTheThrustPerRotor) {
  const kestrel::VehicleParams v = ardrone();
  Eigen::VectorXd w(4);
  const double w_max = std::sqrt(v.maxRotorThrust() / v.thrust_coefficient);
  const double w_idle = std::sqrt(v.minRotorThrust() / v.thrust_coefficient);
  w << w_idle, 0.5 * w_max, w_max, std::nan("");
  const auto a = kestrel_nodes::rotorMarkers(v, "ardrone/base_link", w);
  ASSERT_EQ(a.markers.size(), 8u);
  for (size_t i = 0; i < 4; ++i) {
    const Marker& disc = a.markers[2 * i];
    const Marker& arrow = a.markers[2 * i + 1];
    EXPECT_EQ(disc.type, Marker::CYLINDER);
    EXPECT_EQ(arrow.type, Marker::ARROW);
    EXPECT_EQ(disc.header.frame_id, "ardrone/base_link");
    EXPECT_TRUE(disc.frame_locked);
    EXPECT_NEAR(disc.pose.position.x, v.rotors[i].position.x(), 1e-12) << "rotor " << i;
    EXPECT_NEAR(disc.pose.position.y, v.rotors[i].position.y(), 1e-12) << "rotor " << i;
    const double thrust = std::isfinite(w[i]) ? v.thrust_coefficient * w[i] * w[i] : 0.0;
    ASSERT_EQ(arrow.points.size(), 2u);
    EXPECT_NEAR(arrow.points[1].z - arrow.points[0].z, kestrel_nodes::kArrowMetresPerNewton * thrust, 1e-9)
        << "rotor " << i << " at " << w[i] << " rad/s";
    EXPECT_NEAR(arrow.points[1].x - arrow.points[0].x, 0.0, 1e-12);
    const std::array<float, 3> c = thrustColour(kestrel_nodes::thrustFraction(v, thrust));
    expectColour({disc.color.r, disc.color.g, disc.color.b}, c[0], c[1], c[2], "disc " + std::to_string(i));
    expectColour({arrow.color.r, arrow.color.g, arrow.color.b}, c[0], c[1], c[2], "arrow " + std::to_string(i));
  }
  expectColour({a.markers[0].color.r, a.markers[0].color.g, a.markers[0].color.b}, 0.050f, 0.030f, 0.528f, "idle rotor");
  expectColour({a.markers[4].color.r, a.markers[4].color.g, a.markers[4].color.b}, 0.940f, 0.975f, 0.131f, "rotor at max");
  // A non-finite speed draws no thrust (idle colour), never a NaN marker.
  EXPECT_NEAR(a.markers[7].points[1].z - a.markers[7].points[0].z, 0.0, 1e-12);
}

TEST(Trail, KeepsTheLastWindowSecondsAndReachesBackTheWholeWindow) {
  kestrel_nodes::Trail trail(2.0);
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  const nav_msgs::Path* p = nullptr;
  for (int k = 0; k <= 100; ++k) p = &trail.add(0.1 * k, Eigen::Vector3d(0.1 * k, 0, 1), level);  // 1 m/s for 10 s
  ASSERT_FALSE(p->poses.empty());
  const double oldest = p->poses.front().header.stamp.toSec(), newest = p->poses.back().header.stamp.toSec();
  EXPECT_NEAR(newest, 10.0, 1e-9);
  // The oldest pose kept is the newest one at least 2 s old: 2 s back, or
  // one 0.1 s sample more where the stamps' nanoseconds round it short.
  EXPECT_GE(newest - oldest, 2.0 - 1e-6) << "the trail should span the 2 s window";
  EXPECT_LE(newest - oldest, 2.1 + 1e-6) << "the trail should span the 2 s window, no more";
  // Holding still: no new pose, and the line still reaches 2 s back.
  for (int k = 1; k <= 30; ++k) p = &trail.add(10.0 + 0.1 * k, Eigen::Vector3d(10.0, 0, 1), level);
  EXPECT_NEAR(p->poses.back().header.stamp.toSec(), 10.0, 1e-9);
  EXPECT_GE(13.0 - p->poses.front().header.stamp.toSec(), 2.0 - 1e-9);
  EXPECT_LE(p->poses.size(), 2u) << "only the poses of the last 2 s (the vehicle has not moved for 3 s)";
}

TEST(ReferenceMarkers, ALineThroughThePlanAheadOrNoneWithoutOne) {
  kestrel_msgs::FlightStatus s;
  s.header.frame_id = "world";
  s.state = "flying";
  s.mission = "none";
  const std::vector<Eigen::Vector3d> plan{{0, 0, 1}, {0.5, 0, 1}, {1, 0, 1}};
  auto a = kestrel_nodes::referenceMarkers(s, plan);
  ASSERT_EQ(a.markers.size(), 3u);
  const Marker& line = a.markers[2];
  EXPECT_EQ(line.ns, "reference_ahead");
  EXPECT_EQ(line.type, Marker::LINE_STRIP);
  EXPECT_EQ(line.action, Marker::ADD);
  ASSERT_EQ(line.points.size(), 3u);
  EXPECT_DOUBLE_EQ(line.points[2].x, 1.0);
  a = kestrel_nodes::referenceMarkers(s, {});
  EXPECT_EQ(a.markers[2].action, Marker::DELETE) << "no plan: the line is removed, not left at its last place";
}

}  // namespace
