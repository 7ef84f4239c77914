// Closed-form path trajectories: the helix of [mishra2017] (its table 4.1
// benchmark), a circle (a helix without climb) and a figure-eight
// (x = A sin(w s), y = A/2 sin(2 w s)). A vehicle at rest cannot take a
// path's full speed at once, so the path is followed along a warped time
// s(t) whose rate ramps from 0 to 1 over ramp_time with the C^3 smoothstep
//   s_dot = h(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7,  tau = t / ramp_time
// (so velocity through snap start at zero and stay continuous); after the
// ramp s = t - ramp_time / 2. The derivatives in t follow from those in s by
// the chain rule (Faa di Bruno) up to the snap. ramp_time = 0: no ramp.
#pragma once
#include <limits>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/trajectory/trajectory.hpp"

namespace kestrel {

class WarpedPathTrajectory : public Trajectory {
 public:
  FlatReference at(double t) const override;
  double duration() const override { return duration_; }

 protected:
  WarpedPathTrajectory(double duration, double ramp_time, double yaw) : duration_(duration), ramp_(ramp_time), yaw_(yaw) {}
  // d-th derivative of the path with respect to s, d = 0..4.
  virtual Eigen::Vector3d path(double s, int d) const = 0;

 private:
  double duration_, ramp_, yaw_;
};

struct HelixParams {
  Eigen::Vector3d center{0.0, 0.0, 1.0};  // axis point at the start height [m]
  double radius{1.0};                     // [m]
  double angular_rate{0.5};               // [rad/s] (counter-clockwise seen from above)
  double climb_rate{0.1};                 // [m/s]
  double duration{50.0};                  // [s], ramp included
  double ramp_time{2.0};                  // [s]
  double start_angle{0.0};                // [rad]; the start point is center + r (cos, sin, 0)
  double yaw{0.0};                        // held [rad]
  void validate(ParamCheck& check, const std::string& prefix) const;
  static FieldTable<HelixParams> fields();  // names, limits, units (field_table.hpp)
};

class HelixTrajectory : public WarpedPathTrajectory {
 public:
  explicit HelixTrajectory(const HelixParams& p) : WarpedPathTrajectory(p.duration, p.ramp_time, p.yaw), p_(p) {}
  const char* name() const override { return p_.climb_rate == 0.0 ? "circle" : "helix"; }

 protected:
  Eigen::Vector3d path(double s, int d) const override;

 private:
  HelixParams p_;
};

struct FigureEightParams {
  Eigen::Vector3d center{0.0, 0.0, 1.0};
  double amplitude{1.0};     // A: x in [-A, A], y in [-A/2, A/2] [m]
  double angular_rate{0.5};  // w [rad/s]: one figure every 2 pi / w
  double duration{30.0};
  double ramp_time{2.0};
  double yaw{0.0};
  void validate(ParamCheck& check, const std::string& prefix) const;
  static FieldTable<FigureEightParams> fields();  // names, limits, units (field_table.hpp)
};

class FigureEightTrajectory : public WarpedPathTrajectory {
 public:
  explicit FigureEightTrajectory(const FigureEightParams& p)
      : WarpedPathTrajectory(p.duration, p.ramp_time, p.yaw), p_(p) {}
  const char* name() const override { return "figure_eight"; }

 protected:
  Eigen::Vector3d path(double s, int d) const override;

 private:
  FigureEightParams p_;
};

}  // namespace kestrel
