#include "kestrel/trajectory/polynomial_trajectories.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kestrel/common/euler_angles.hpp"
#include "kestrel/trajectory/piecewise_flat_output.hpp"

namespace kestrel {

Eigen::VectorXd QuinticTrajectory::coefficients(double q0, double v0, double a0, double qf, double vf, double af,
                                                double T) {
  Eigen::Matrix<double, 6, 6> m;
  m.row(0) = Polynomial::basis(0.0, 0, 6);
  m.row(1) = Polynomial::basis(0.0, 1, 6);
  m.row(2) = Polynomial::basis(0.0, 2, 6);
  m.row(3) = Polynomial::basis(T, 0, 6);
  m.row(4) = Polynomial::basis(T, 1, 6);
  m.row(5) = Polynomial::basis(T, 2, 6);
  Eigen::Matrix<double, 6, 1> b;
  b << q0, v0, a0, qf, vf, af;
  return m.fullPivLu().solve(b);
}

QuinticTrajectory::QuinticTrajectory(const TrajectoryEnd& s, const TrajectoryEnd& e, double duration) : T_(duration) {
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw std::invalid_argument("quintic trajectory: duration must be a finite number > 0 s");
  for (int i = 0; i < 3; ++i)
    axis_[i] = Polynomial(coefficients(s.position[i], s.velocity[i], s.acceleration[i], e.position[i], e.velocity[i],
                                       e.acceleration[i], T_));
  // Yaw the short way round, from the start heading.
  yaw_ = Polynomial(coefficients(s.yaw, 0.0, 0.0, s.yaw + wrapAngle(e.yaw - s.yaw), 0.0, 0.0, T_));
}

FlatReference QuinticTrajectory::at(double t) const {
  const double tt = std::clamp(t, 0.0, T_);
  FlatReference r;
  for (int i = 0; i < 3; ++i) {
    r.position[i] = axis_[i].derivative(tt, 0);
    r.velocity[i] = axis_[i].derivative(tt, 1);
    r.acceleration[i] = axis_[i].derivative(tt, 2);
    r.jerk[i] = t > T_ ? 0.0 : axis_[i].derivative(tt, 3);
    r.snap[i] = t > T_ ? 0.0 : axis_[i].derivative(tt, 4);
  }
  r.yaw = wrapAngle(yaw_.derivative(tt, 0));
  r.yaw_rate = t > T_ ? 0.0 : yaw_.derivative(tt, 1);
  r.yaw_acceleration = t > T_ ? 0.0 : yaw_.derivative(tt, 2);
  return r;
}

QuinticTrajectory smoothGoTo(const Eigen::Vector3d& from, double yaw_from, const Eigen::Vector3d& to, double yaw_to,
                             double max_speed, double max_acceleration, double min_duration) {
  const double d = (to - from).norm();
  // Rest-to-rest quintic: v_max = 15 d / (8 T), a_max = 10 d / (sqrt(3) T^2).
  double T = std::max(min_duration, 15.0 * d / (8.0 * max_speed));
  T = std::max(T, std::sqrt(10.0 * d / (std::sqrt(3.0) * max_acceleration)));
  TrajectoryEnd s, e;
  s.position = from;
  s.yaw = yaw_from;
  e.position = to;
  e.yaw = yaw_to;
  return QuinticTrajectory(s, e, T);
}

void MinimumSnapTrajectory::validate(const std::vector<Waypoint>& w, const std::vector<double>& times,
                                     ParamCheck& check) {
  if (w.size() > kMaxSegments + 1 || times.size() > kMaxSegments) {
    check.fail("waypoints", "at most " + std::to_string(kMaxSegments + 1) + " waypoints (" + std::to_string(kMaxSegments) +
                                " segments; got " + std::to_string(w.size()) + " waypoints, " +
                                std::to_string(times.size()) + " segment times)");
    return;  // nothing else is looked at: a huge request costs no more than this
  }
  if (w.size() < 2) check.fail("waypoints", "needs at least 2 waypoints (got " + std::to_string(w.size()) + ")");
  if (times.size() + 1 != w.size())
    check.fail("segment_times", "needs one time per segment: " + std::to_string(w.size() > 0 ? w.size() - 1 : 0) +
                                    " for " + std::to_string(w.size()) + " waypoints (got " +
                                    std::to_string(times.size()) + ")");
  for (size_t i = 0; i < times.size(); ++i) check.inRange("segment_times[" + std::to_string(i) + "]", times[i], 0.05, 1e4);
  for (size_t i = 0; i < w.size(); ++i) {
    check.finite("waypoints[" + std::to_string(i) + "].position", w[i].position);
    check.finite("waypoints[" + std::to_string(i) + "].yaw", w[i].yaw);
  }
}

MinimumSnapTrajectory::MinimumSnapTrajectory(const std::vector<Waypoint>& w, const std::vector<double>& times)
    : segment_times_(times) {
  ParamCheck check;
  validate(w, times, check);
  if (!check.ok()) throw std::invalid_argument("minimum-snap trajectory: " + check.summary());
  const int n = static_cast<int>(times.size());
  knots_.assign(1, 0.0);
  for (double t : times) knots_.push_back(knots_.back() + t);
  constexpr int kC = 8;  // coefficients per piece (degree 7)
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kC * n, kC * n);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(kC * n);
    int row = 0;
    for (int s = 0; s < n; ++s) {  // positions at both ends of every piece
      a.block(row, kC * s, 1, kC) = Polynomial::basis(0.0, 0, kC);
      b[row++] = w[static_cast<size_t>(s)].position[axis];
      a.block(row, kC * s, 1, kC) = Polynomial::basis(times[static_cast<size_t>(s)], 0, kC);
      b[row++] = w[static_cast<size_t>(s) + 1].position[axis];
    }
    for (int d = 1; d <= 3; ++d) {  // at rest at both ends
      a.block(row++, 0, 1, kC) = Polynomial::basis(0.0, d, kC);
      a.block(row++, kC * (n - 1), 1, kC) = Polynomial::basis(times.back(), d, kC);
    }
    for (int s = 0; s + 1 < n; ++s)  // C^6 at the interior waypoints
      for (int d = 1; d <= 6; ++d) {
        a.block(row, kC * s, 1, kC) = Polynomial::basis(times[static_cast<size_t>(s)], d, kC);
        a.block(row, kC * (s + 1), 1, kC) = -Polynomial::basis(0.0, d, kC);
        ++row;
      }
    const Eigen::VectorXd c = a.fullPivLu().solve(b);
    for (int s = 0; s < n; ++s) pieces_[axis].emplace_back(c.segment(kC * s, kC));
  }
  double yaw = w.front().yaw;
  for (int s = 0; s < n; ++s) {
    const double next = yaw + wrapAngle(w[static_cast<size_t>(s) + 1].yaw - yaw);
    yaw_.emplace_back(QuinticTrajectory::coefficients(yaw, 0.0, 0.0, next, 0.0, 0.0, times[static_cast<size_t>(s)]));
    yaw = next;
  }
}


FlatReference MinimumSnapTrajectory::at(double t) const { return samplePieces(knots_, pieces_, yaw_, t); }

double MinimumSnapTrajectory::snapCost() const {
  // Snap of a degree-7 piece is degree 3; integrate its square exactly by
  // Gauss-Legendre with 4 points (exact to degree 7).
  const double xg[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  const double wg[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  double cost = 0.0;
  for (size_t s = 0; s < segment_times_.size(); ++s) {
    const double h = segment_times_[s];
    for (int g = 0; g < 4; ++g) {
      const double u = 0.5 * h * (xg[g] + 1.0);
      double sq = 0.0;
      for (int i = 0; i < 3; ++i) sq += std::pow(pieces_[i][s].derivative(u, 4), 2);
      cost += 0.5 * h * wg[g] * sq;
    }
  }
  return cost;
}

}  // namespace kestrel
