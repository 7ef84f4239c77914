#include "kestrel/trajectory/periodic_trajectories.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {
namespace {

// s(t) and its first four derivatives.
void warp(double t, double ramp, double out[5]) {
  if (ramp <= 0.0 || t >= ramp) {
    out[0] = t - 0.5 * std::max(ramp, 0.0);
    out[1] = 1.0;
    out[2] = out[3] = out[4] = 0.0;
    return;
  }
  const double x = std::max(t, 0.0) / ramp;
  const double x2 = x * x, x3 = x2 * x, x4 = x3 * x;
  out[0] = ramp * (7.0 * x4 * x - 14.0 * x4 * x2 + 10.0 * x4 * x3 - 2.5 * x4 * x4);
  out[1] = 35.0 * x4 - 84.0 * x4 * x + 70.0 * x4 * x2 - 20.0 * x4 * x3;
  out[2] = (140.0 * x3 - 420.0 * x4 + 420.0 * x4 * x - 140.0 * x4 * x2) / ramp;
  out[3] = (420.0 * x2 - 1680.0 * x3 + 2100.0 * x4 - 840.0 * x4 * x) / (ramp * ramp);
  out[4] = (840.0 * x - 5040.0 * x2 + 8400.0 * x3 - 4200.0 * x4) / (ramp * ramp * ramp);
}

// d-th derivative of sin(w s + phase) / cos(...) with respect to s.
double sinD(double w, double s, double phase, int d) { return std::pow(w, d) * std::sin(w * s + phase + d * M_PI / 2.0); }
double cosD(double w, double s, double phase, int d) { return std::pow(w, d) * std::cos(w * s + phase + d * M_PI / 2.0); }

}  // namespace

FlatReference WarpedPathTrajectory::at(double t) const {
  const double tt = std::clamp(t, 0.0, duration_);
  double s[5];
  warp(tt, ramp_, s);
  Eigen::Vector3d f[5];
  for (int d = 0; d <= 4; ++d) f[d] = path(s[0], d);
  FlatReference r;
  r.position = f[0];
  r.yaw = yaw_;
  if (t > duration_) return r;  // at rest at the end point
  r.velocity = f[1] * s[1];
  r.acceleration = f[2] * s[1] * s[1] + f[1] * s[2];
  r.jerk = f[3] * std::pow(s[1], 3) + 3.0 * f[2] * s[1] * s[2] + f[1] * s[3];
  r.snap = f[4] * std::pow(s[1], 4) + 6.0 * f[3] * s[1] * s[1] * s[2] + f[2] * (3.0 * s[2] * s[2] + 4.0 * s[1] * s[3]) +
           f[1] * s[4];
  return r;
}

FieldTable<HelixParams> HelixParams::fields() {
  using P = HelixParams;
  return FieldTable<P>()
      .vector("center", &P::center, finiteOnly(), Need::kOptional)
      .number("radius", &P::radius, between(0.01, 100.0), Need::kOptional)
      .number("angular_rate", &P::angular_rate, between(-10.0, 10.0), Need::kOptional)
      .number("climb_rate", &P::climb_rate, between(-5.0, 5.0), Need::kOptional)
      .number("duration_s", &P::duration, between(0.1, 3600.0), Need::kOptional)
      .number("ramp_s", &P::ramp_time, nonNegative(), Need::kOptional)
      .number("start_angle_deg", &P::start_angle, finiteOnly(), Need::kOptional, kDegrees)
      .number("yaw_deg", &P::yaw, finiteOnly(), Need::kOptional, kDegrees);
}

void HelixParams::validate(ParamCheck& check, const std::string& f) const {
  ParamCheck c(f);
  fields().check(*this, c);
  c.inRange("ramp_s", ramp_time, 0.0, duration);
  check.merge(c);
}

Eigen::Vector3d HelixTrajectory::path(double s, int d) const {
  const double w = p_.angular_rate, r = p_.radius, a = p_.start_angle;
  Eigen::Vector3d v(r * cosD(w, s, a, d), r * sinD(w, s, a, d), 0.0);
  if (d == 0) v += p_.center + Eigen::Vector3d(0.0, 0.0, p_.climb_rate * s);
  else if (d == 1) v.z() = p_.climb_rate;
  return v;
}

FieldTable<FigureEightParams> FigureEightParams::fields() {
  using P = FigureEightParams;
  return FieldTable<P>()
      .vector("center", &P::center, finiteOnly(), Need::kOptional)
      .number("amplitude", &P::amplitude, between(0.01, 100.0), Need::kOptional)
      .number("angular_rate", &P::angular_rate, between(-10.0, 10.0), Need::kOptional)
      .number("duration_s", &P::duration, between(0.1, 3600.0), Need::kOptional)
      .number("ramp_s", &P::ramp_time, nonNegative(), Need::kOptional)
      .number("yaw_deg", &P::yaw, finiteOnly(), Need::kOptional, kDegrees);
}

void FigureEightParams::validate(ParamCheck& check, const std::string& f) const {
  ParamCheck c(f);
  fields().check(*this, c);
  c.inRange("ramp_s", ramp_time, 0.0, duration);
  check.merge(c);
}

Eigen::Vector3d FigureEightTrajectory::path(double s, int d) const {
  const double w = p_.angular_rate, a = p_.amplitude;
  Eigen::Vector3d v(a * sinD(w, s, 0.0, d), 0.5 * a * sinD(2.0 * w, s, 0.0, d), 0.0);
  if (d == 0) v += p_.center;
  return v;
}

}  // namespace kestrel
