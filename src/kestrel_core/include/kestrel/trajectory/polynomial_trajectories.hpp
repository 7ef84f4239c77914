// Polynomial trajectories.
//
// QuinticTrajectory ([me425_hw2] eq. 8-9): per axis the fifth-order polynomial
// that meets position, velocity and acceleration at both ends, over a given
// duration; yaw likewise. smoothGoTo() is the rest-to-rest case whose
// duration keeps the peak speed and acceleration under given limits.
//
// MinimumSnapTrajectory ([multicopter_tutorial]): through waypoints with given segment
// times, starting and ending at rest (velocity, acceleration, jerk zero),
// the piecewise seventh-order polynomial per axis that minimises the
// integral of the squared snap. Its Euler-Lagrange condition makes every
// piece a degree-7 polynomial and the whole curve continuous up to the sixth
// derivative at the interior waypoints; with the 8 N conditions (two
// positions per segment, three end derivatives at each end, six continuity
// conditions per interior waypoint) it is the solution of one square linear
// system per axis. Yaw is interpolated with a quintic per segment (rest to
// rest at each waypoint).
#pragma once
#include <vector>

#include "kestrel/common/param_check.hpp"
#include "kestrel/common/polynomial.hpp"
#include "kestrel/trajectory/trajectory.hpp"

namespace kestrel {

struct TrajectoryEnd {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};
  double yaw{0.0};
};

class QuinticTrajectory : public Trajectory {
 public:
  QuinticTrajectory(const TrajectoryEnd& start, const TrajectoryEnd& end, double duration);
  FlatReference at(double t) const override;
  double duration() const override { return T_; }
  const char* name() const override { return "quintic"; }

  // The coefficients a0..a5 of [me425_hw2] eq. 8 for one axis.
  static Eigen::VectorXd coefficients(double q0, double v0, double a0, double qf, double vf, double af, double T);

 private:
  Polynomial axis_[3];
  Polynomial yaw_;
  double T_;
};

// Rest-to-rest quintic from a to b whose peak speed (15/8 d / T) and peak
// acceleration (10 / sqrt(3) d / T^2) stay within the limits; yaw the short
// way round. At least min_duration long.
QuinticTrajectory smoothGoTo(const Eigen::Vector3d& from, double yaw_from, const Eigen::Vector3d& to, double yaw_to,
                             double max_speed, double max_acceleration, double min_duration = 0.5);

struct Waypoint {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  double yaw{0.0};
};

class MinimumSnapTrajectory : public Trajectory {
 public:
  // waypoints.size() = segment_times.size() + 1 >= 2; every segment time > 0.
  MinimumSnapTrajectory(const std::vector<Waypoint>& waypoints, const std::vector<double>& segment_times);
  FlatReference at(double t) const override;
  double duration() const override { return knots_.back(); }
  const char* name() const override { return "minimum_snap"; }
  // Integral of |snap|^2 over the whole trajectory (exact, from the coefficients).
  double snapCost() const;

  // At most this many segments: the solve is a dense LU of 8 x segments
  // unknowns per axis, O(segments^3) (250 segments held the position
  // controller's service thread, and an emergency stop behind it, for 6 s).
  // Measured here (Release, one core): 16 segments 5 ms, 32 segments 41 ms,
  // 64 segments 298 ms.
  static constexpr size_t kMaxSegments = 32;
  static void validate(const std::vector<Waypoint>& waypoints, const std::vector<double>& segment_times,
                       ParamCheck& check);

 private:
  std::vector<double> segment_times_, knots_;  // knots_[i] = start time of segment i; back() = end
  std::vector<Polynomial> pieces_[3];          // per axis, per segment, in local time
  std::vector<Polynomial> yaw_;
};

}  // namespace kestrel
