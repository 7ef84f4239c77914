// The predictor as the node runs it: fuse the measurement of this tick (if
// one arrived), then predict to the moment the next command will act.
#pragma once
#include <optional>

#include "kestrel/common/loop_messages.hpp"
#include "kestrel/predictor/latency_estimator.hpp"
#include "kestrel/predictor/predictor.hpp"

namespace kestrel {

class PredictorLoop {
 public:
  explicit PredictorLoop(const PredictorParams& p) : predictor_(p), latency_(latencyParams(p)) {}

  // Every command the position controller issued, in order.
  void addCommand(const AttitudeSetpoint& sp);
  // A telemetered onboard IMU sample (predictor.imu_telemetry).
  void addImu(const ImuSample& s) { predictor_.addImu(s); }
  // The vehicle's echo of the setpoint it flew, as the telemetry brings it
  // (every onboard tick, telemetry_delay_s late).
  void addEcho(const UplinkEcho& e) { latency_.addEcho(e); }
  StateEstimate update(double now, const std::optional<PoseMeasurement>& m);
  PredictorStatus lastStatus() const { return status_; }
  const Predictor& predictor() const { return predictor_; }
  void setCompensate(bool on) { predictor_.setCompensate(on); }
  void retune(const PredictorParams& p) { predictor_.retune(p); }  // Predictor::retune
  // The measured total latency (command issue -> measurement of its effect
  // arriving): uplink delay from the vehicle's echo plus the motion-capture
  // delay from the samples' stamps (latency_estimator.hpp).
  bool latencyEstimate(double& delay_s) const { return latency_.estimate(delay_s); }
  const LatencyEstimator& latency() const { return latency_; }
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
