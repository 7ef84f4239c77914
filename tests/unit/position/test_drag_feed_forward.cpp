// The rotor-drag feed-forward (Faessler, Franchi, Scaramuzza, RA-L 2018;
// position_control.hpp): a point mass whose thrust acts along z_B and
// which meets the drag -d (v - (z_B . v) z_B), d = c_rd sqrt(n T / k_F) / m,
// flown by the nonlinear PD law along a 1 m circle at 0.2 Hz. With the
// feed-forward the PD has nothing left to fight; without it the drag costs
// centimetres (the Crazyflie's figures, issue 16).
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/common/rotor_drag_model.hpp"
#include "kestrel/position/position_control.hpp"
#include "kestrel/trajectory/periodic_trajectories.hpp"

namespace {

kestrel::RotorDragModel crazyflieDrag() {
  kestrel::RotorDragModel d;
  d.coefficient = 1.025e-6;
  d.thrust_coefficient = 1.28192e-8;
  d.rotors = 4;
  d.mass = 0.028;
  return d;
}

TEST(RotorDragModel, LinearCoefficientFollowsTheRotorSpeeds) {
  const kestrel::RotorDragModel d = crazyflieDrag();
  const double hover = d.mass * 9.81;
  const double w_h = std::sqrt(hover / 4.0 / d.thrust_coefficient);
  EXPECT_NEAR(d.linearCoefficient(hover), d.coefficient * 4.0 * w_h / d.mass, 1e-12) << "c_rd sum(w) / m at hover";
  EXPECT_NEAR(d.linearCoefficient(4.0 * hover), 2.0 * d.linearCoefficient(hover), 1e-12) << "sqrt of the thrust";
  // No component along the thrust axis.
  const Eigen::Vector3d z = Eigen::Vector3d(0.1, -0.2, 1.0).normalized();
  EXPECT_NEAR(d.acceleration(hover, z, Eigen::Vector3d(1.0, 2.0, -0.5)).dot(z), 0.0, 1e-15);
  EXPECT_EQ(kestrel::RotorDragModel{}.acceleration(hover, z, Eigen::Vector3d::Ones()), Eigen::Vector3d::Zero());
}

// RMSE over the circle after the ramp [m].
double circleRmse(bool feed_forward) {
  kestrel::HelixParams h;
  h.climb_rate = 0.0;
  h.radius = 1.0;
  h.angular_rate = 2.0 * M_PI * 0.2;
  h.duration = 20.0;
  h.ramp_time = 2.0;
  h.center = Eigen::Vector3d(0.0, 0.0, 1.0);
  const kestrel::HelixTrajectory circle(h);
  const kestrel::RotorDragModel drag = crazyflieDrag();
  kestrel::PdPositionParams p;
  p.flatness_feed_forward = true;
  p.drag_feed_forward = feed_forward;
  const double m = drag.mass, g = 9.81, dt = 1e-3;
  kestrel::PdPositionController law(p, m, g, 0.0, 1.0, drag);
  kestrel::PositionEstimate x;
  x.position = circle.at(0.0).position;
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 20000; ++k) {
    const kestrel::FlatReference f = circle.at(k * dt);
    kestrel::PositionReference r;
    r.position = f.position;
    r.velocity = f.velocity;
    r.acceleration = f.acceleration;
    r.jerk = f.jerk;
    r.snap = f.snap;
    r.yaw = f.yaw;
    const kestrel::ThrustCommand c = law.update(x, r, dt);
    const Eigen::Vector3d z_b = c.attitude * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d a = z_b * (c.thrust / m) - Eigen::Vector3d(0.0, 0.0, g) + drag.acceleration(c.thrust, z_b, x.velocity);
    x.velocity += a * dt;
    x.position += x.velocity * dt;
    if (k * dt > 4.0) {
      sum += (circle.at((k + 1) * dt).position - x.position).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

TEST(DragFeedForward, TheCircleIsFlownAsIfThereWereNoDrag) {
  const double with = circleRmse(true), without = circleRmse(false);
  EXPECT_LT(with, 1e-3) << "m RMSE with the feed-forward (the Euler integration of this test alone leaves 0.5 mm)";
  EXPECT_GT(without, 0.03) << "m RMSE without it: the drag is what the PD fights";
  std::printf("point mass with rotor drag, 1 m circle at 0.2 Hz: RMSE %.3g m with the feed-forward, %.3g m without\n",
              with, without);
}

TEST(DragFeedForward, OffOrWithoutADragModelTheLawIsUnchanged) {
  kestrel::PdPositionParams p;
  p.flatness_feed_forward = true;
  kestrel::PositionEstimate x;
  kestrel::PositionReference r;
  r.velocity = Eigen::Vector3d(1.0, 0.5, 0.2);
  r.acceleration = Eigen::Vector3d(0.3, -0.2, 0.1);
  kestrel::PdPositionController plain(p, 0.028, 9.81, 0.0, 1.0);
  kestrel::PdPositionController off(p, 0.028, 9.81, 0.0, 1.0, crazyflieDrag());
  p.drag_feed_forward = true;
  kestrel::PdPositionController no_model(p, 0.028, 9.81, 0.0, 1.0);
  kestrel::PdPositionController on(p, 0.028, 9.81, 0.0, 1.0, crazyflieDrag());
  const kestrel::ThrustCommand a = plain.update(x, r), b = off.update(x, r), c = no_model.update(x, r), d = on.update(x, r);
  EXPECT_EQ(a.thrust, b.thrust);
  EXPECT_EQ(a.thrust, c.thrust);
  EXPECT_TRUE(a.attitude.isApprox(b.attitude, 0.0) && a.attitude.isApprox(c.attitude, 0.0));
  EXPECT_GT(d.attitude.angularDistance(a.attitude), 0.01) << "rad: the drag tilts the thrust axis into the velocity";
}

}  // namespace
