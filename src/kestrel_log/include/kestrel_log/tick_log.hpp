// Per-tick CSV log of a run. The simulator node writes the simulator-side
// columns; the batch runner writes those plus the estimate, the reference and
// the setpoints, so the two logs of one scenario can be compared column by
// column (tests/integration/batch_vs_lockstep.sh).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "kestrel/sim/simulator.hpp"

namespace kestrel_log {

struct TickRecord {
  int64_t tick{0};
  double t{0.0};
  Eigen::Vector3d position, velocity, angular_velocity;
  Eigen::Quaterniond attitude;
  Eigen::VectorXd rotor_speeds;
  Eigen::VectorXd motor_commands;
  Eigen::Vector3d wind{Eigen::Vector3d::Zero()};
  // Controller side (batch runner only).
  bool armed{false};
  Eigen::Vector3d estimate_position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d estimate_velocity{Eigen::Vector3d::Zero()};
  Eigen::Vector3d estimate_external_acceleration{Eigen::Vector3d::Zero()};  // the predictor's model-error estimate
  double latency_estimate{0.0};  // the predictor's measured latency [s] (latency_estimator.hpp), NaN while none
  Eigen::Vector3d reference_position{Eigen::Vector3d::Zero()};
  double reference_yaw{0.0};
  Eigen::VectorXd thrust_setpoints;
};

// The simulator-side columns of the current tick (state before the step,
// the commands applied over it, the wind).
TickRecord simulatorRecord(const kestrel::Simulator& sim, const Eigen::VectorXd& commands, const Eigen::Vector3d& wind);

// The log's columns in order: the CSV header, and the columns of the Python
// module's log arrays (tick, t, px ... thrust_sp<N-1>).
std::vector<std::string> tickColumns(size_t rotors, bool controller_columns);
// One record as those columns (the tick and `armed` as exact doubles); `out`
// holds tickColumns(...).size() values.
void flattenTick(const TickRecord& r, size_t rotors, bool controller_columns, double* out);

class TickLog {
 public:
  // controller_columns: also write the estimate, reference and setpoints.
  TickLog(const std::string& path, size_t rotors, bool controller_columns);
  bool good() const { return static_cast<bool>(out_); }
  void write(const TickRecord& r);
  void flush() { out_.flush(); }

 private:
  std::ofstream out_;
  size_t rotors_;
  bool controller_;
  std::vector<double> row_;  // the record flattened, reused
};

}  // namespace kestrel_log
