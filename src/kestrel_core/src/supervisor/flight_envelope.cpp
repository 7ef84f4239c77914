#include "kestrel/supervisor/flight_envelope.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {
namespace {

EnvelopeCheck breach(const char* what, double value, const char* unit, double t, const char* relation, double limit,
                     const char* source) {
  EnvelopeCheck c;
  c.ok = false;
  c.why = FixedText<256>::format("%s %.3g %s at t = %.2f s %s %s %.3g %s", what, value, unit, t, relation, source, limit,
                                 unit);
  return c;
}

}  // namespace

EnvelopeCheck checkReference(const FlatReference& r, double t, const FlightEnvelope& e) {
  if (!r.position.allFinite() || !r.velocity.allFinite() || !r.acceleration.allFinite() || !r.jerk.allFinite() ||
      !std::isfinite(r.yaw) || !std::isfinite(r.yaw_rate)) {
    EnvelopeCheck c;
    c.ok = false;
    c.why = FixedText<256>::format("non-finite reference at t = %.2f s", t);
    return c;
  }
  for (int i = 0; i < 3; ++i) {
    static const char* const kAxis[3] = {"x", "y", "z"};
    if (r.position[i] < e.fence_min[i])
      return breach(kAxis[i], r.position[i], "m", t, "is below", e.fence_min[i], "the geofence's");
    if (r.position[i] > e.fence_max[i])
      return breach(kAxis[i], r.position[i], "m", t, "is above", e.fence_max[i], "the geofence's");
  }
  if (r.position.z() < e.min_height)
    return breach("height", r.position.z(), "m", t, "is below", e.min_height, "the minimum flight height");
  const double speed = r.velocity.norm();
  if (speed > e.max_speed) return breach("speed", speed, "m/s", t, "exceeds", e.max_speed, "supervisor.max_speed");
  const double horizontal = r.acceleration.head<2>().norm();
  if (horizontal > e.max_horizontal_accel)
    return breach("horizontal acceleration", horizontal, "m/s^2", t, "exceeds", e.max_horizontal_accel,
                  "position.max_horizontal_accel");
  if (r.acceleration.z() > e.max_up_accel)
    return breach("upward acceleration", r.acceleration.z(), "m/s^2", t, "exceeds", e.max_up_accel,
                  "position.max_up_accel");
  if (-r.acceleration.z() > e.max_down_accel)
    return breach("downward acceleration", -r.acceleration.z(), "m/s^2", t, "exceeds", e.max_down_accel,
                  "position.max_down_accel");
  const Eigen::Vector3d f = r.acceleration + Eigen::Vector3d(0.0, 0.0, e.gravity);
  const double thrust = f.norm();
  if (thrust > e.max_thrust_accel)
    return breach("collective thrust", thrust, "m/s^2", t, "exceeds", e.max_thrust_accel, "the rotors' maximum");
  // f.z() <= 0 (falling faster than gravity) is past max_down_accel already
  // for any vehicle with max_down_accel < g; the tilt is then at least 90 deg.
  const double tilt = std::atan2(f.head<2>().norm(), f.z());
  if (tilt > e.max_tilt)
    return breach("tilt", tilt * 180.0 / M_PI, "deg", t, "exceeds", e.max_tilt * 180.0 / M_PI, "position.max_tilt");
  if (thrust > 1e-9) {
    const Eigen::Vector3d z = f / thrust;
    const double roll_pitch_rate = (r.jerk - r.jerk.dot(z) * z).norm() / thrust;
    const double rate = std::hypot(roll_pitch_rate, r.yaw_rate);
    if (rate > e.max_body_rate)
      return breach("body rate", rate, "rad/s", t, "exceeds", e.max_body_rate, "supervisor.max_body_rate");
  }
  return {};
}

EnvelopeCheck checkTrajectory(const Trajectory& tr, const FlightEnvelope& e, double step) {
  EnvelopeCheck c;
  const double T = tr.duration();
  if (!std::isfinite(T) || T < 0.0) {
    c.ok = false;
    c.why = "duration must be finite and >= 0 s";
  } else {
    const long n = static_cast<long>(std::ceil(T / step));
    for (long i = 0; i <= n && c.ok; ++i) {
      const double t = std::min(T, static_cast<double>(i) * step);
      c = checkReference(tr.at(t), t, e);
    }
  }
  c.checked = &tr;
  return c;
}

}  // namespace kestrel
