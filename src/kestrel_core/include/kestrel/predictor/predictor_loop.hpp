// The predictor as the node runs it: fuse the measurement of this tick (if
// one arrived), then predict to the moment the next command will act.
#pragma once
#include <optional>

#include "kestrel/predictor/latency_estimator.hpp"
#include "kestrel/common/loop_messages.hpp"
#include "kestrel/common/loop_messages.hpp"
#include "kestrel/predictor/predictor.hpp"

namespace kestrel {

class PredictorLoop {
 public:
  explicit PredictorLoop(const PredictorParams& p) : predictor_(p), latency_(latencyParams(p)) {}

  // Every command the position controller issued, in order.
  void addCommand(const AttitudeSetpoint& sp);
  // A telemetered onboard IMU sample (predictor.imu_telemetry).
  void addImu(const ImuSample& s) { predictor_.addImu(s); }
  StateEstimate update(double now, const std::optional<PoseMeasurement>& m);
  PredictorStatus lastStatus() const { return status_; }
  const Predictor& predictor() const { return predictor_; }
  void setCompensate(bool on) { predictor_.setCompensate(on); }
  // Online estimate of the total latency (command issue -> measurement of
  // its effect arriving), from the command-response (latency_estimator.hpp).
  bool latencyEstimate(double& delay_s) const { return latency_.estimate(delay_s); }
  static LatencyEstimatorParams latencyParams(const PredictorParams& p);

 private:
  Predictor predictor_;
  LatencyEstimator latency_;
  PredictorStatus status_{PredictorStatus::kNoMeasurement};
  std::optional<PoseMeasurement> last_;  // forwarded to the vehicle's estimator
  IssuedCommand last_command_;
  bool has_last_{false};
};

}  // namespace kestrel
