// Figures of merit for a position step and a hover window, computed from a
// sampled trajectory. Used by tests and benchmarks alike.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace kestrel {

struct TrajectorySample {
  double t{0.0};
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
};

struct StepResponse {
  double settling_time{-1.0};  // [s] after the step until |error| stays within the band; -1: never
  double overshoot{0.0};       // fraction of the step size beyond the goal along the step direction
  double final_error{0.0};     // [m] at the last sample
};

// Samples from the moment of the step on; start and goal are the old and new
// goals; band is the settling band radius [m].
StepResponse analyseStep(const std::vector<TrajectorySample>& samples, double t_step, const Eigen::Vector3d& start,
                         const Eigen::Vector3d& goal, double band);

// Largest distance from target over the samples [m]; -1 when empty.
double maxDeviation(const std::vector<TrajectorySample>& samples, const Eigen::Vector3d& target);

}  // namespace kestrel
