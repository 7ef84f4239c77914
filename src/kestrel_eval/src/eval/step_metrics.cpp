#include "kestrel/eval/step_metrics.hpp"

#include <algorithm>

namespace kestrel {

StepResponse analyseStep(const std::vector<TrajectorySample>& samples, double t_step, const Eigen::Vector3d& start,
                         const Eigen::Vector3d& goal, double band) {
  StepResponse r;
  if (samples.empty()) return r;
  const Eigen::Vector3d d = goal - start;
  const double size = d.norm();
  const Eigen::Vector3d dir = size > 0.0 ? Eigen::Vector3d(d / size) : Eigen::Vector3d::UnitX();
  double last_outside = t_step;
  bool ever_outside = false;
  for (const TrajectorySample& s : samples) {
    if (s.t < t_step) continue;
    const double beyond = (s.position - goal).dot(dir);
    if (size > 0.0) r.overshoot = std::max(r.overshoot, beyond / size);
    if ((s.position - goal).norm() > band) {
      last_outside = s.t;
      ever_outside = true;
    }
  }
  r.final_error = (samples.back().position - goal).norm();
  const bool settled = r.final_error <= band;
  r.settling_time = settled ? (ever_outside ? last_outside - t_step : 0.0) : -1.0;
  return r;
}

double maxDeviation(const std::vector<TrajectorySample>& samples, const Eigen::Vector3d& target) {
  double m = -1.0;
  for (const TrajectorySample& s : samples) m = std::max(m, (s.position - target).norm());
  return m;
}

}  // namespace kestrel
