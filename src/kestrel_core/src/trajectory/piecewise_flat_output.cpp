#include "kestrel/trajectory/piecewise_flat_output.hpp"

#include <algorithm>

#include "kestrel/common/euler_angles.hpp"

namespace kestrel {

FlatReference samplePieces(const std::vector<double>& knots, const std::vector<Polynomial> (&pieces)[3],
                           const std::vector<Polynomial>& yaw, double t) {
  const double tt = std::clamp(t, 0.0, knots.back());
  size_t s = static_cast<size_t>(std::upper_bound(knots.begin(), knots.end(), tt) - knots.begin());
  s = std::min(s == 0 ? 0 : s - 1, knots.size() - 2);
  const double u = tt - knots[s];
  const bool after = t > knots.back();  // at rest at the end
  FlatReference r;
  for (int i = 0; i < 3; ++i) {
    const Polynomial& p = pieces[i][s];
    r.position[i] = p.derivative(u, 0);
    if (after) continue;
    r.velocity[i] = p.derivative(u, 1);
    r.acceleration[i] = p.derivative(u, 2);
    r.jerk[i] = p.derivative(u, 3);
    r.snap[i] = p.derivative(u, 4);
  }
  r.yaw = wrapAngle(yaw[s].derivative(u, 0));
  if (!after) {
    r.yaw_rate = yaw[s].derivative(u, 1);
    r.yaw_acceleration = yaw[s].derivative(u, 2);
  }
  return r;
}

}  // namespace kestrel
