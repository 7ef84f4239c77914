// The whole hierarchy in one process, in the same tick order as the
// lockstep multi-process chain:
//   sim(k) -> predictor(k) -> position(k) -> uplink delay -> attitude(k)
//   -> ESC(k) -> sim integrates k -> k+1;
// the vehicle's telemetry (its echo of the setpoint flown at k, and with
// predictor.imu_telemetry the IMU of k) reaches the predictor at
// k + telemetry delay.
// Used by tests and, later, by the batch runner.
#pragma once
#include <optional>

#include "kestrel/attitude/attitude_loop.hpp"
#include "kestrel/chain/chain_config.hpp"
#include "kestrel/chain/chain_stage.hpp"
#include "kestrel/esc/esc_bank.hpp"
#include "kestrel/links/telemetry_delay.hpp"
#include "kestrel/links/uplink_delay.hpp"
#include "kestrel/sim/motion_capture.hpp"
#include "kestrel/position/position_loop.hpp"
#include "kestrel/predictor/predictor_loop.hpp"
#include "kestrel/sim/simulated_world.hpp"
#include "kestrel/sim/simulator.hpp"

namespace kestrel {

class InProcessChain {
 public:
  explicit InProcessChain(const ChainConfig& c);

  void step() { step(nullptr); }  // one tick of the whole chain
  // The same, telling `observer` (if any) as each stage begins and ends.
  void step(ChainStageObserver* observer);
  const Simulator& sim() const { return world_.sim(); }
  const SimulatedWorld& world() const { return world_; }
  PositionLoop& position() { return position_; }
  const PositionLoop& position() const { return position_; }
  const AttitudeLoop& attitude() const { return attitude_; }
  const StateEstimate& estimate() const { return estimate_; }
  const PredictorLoop& predictor() const { return predictor_; }
  const AttitudeSetpoint& attitudeSetpoint() const { return setpoint_; }
  const RotorThrustSetpoint& thrustSetpoint() const { return thrusts_; }
  const Eigen::VectorXd& motorCommands() const { return commands_; }
  const Eigen::Vector3d& wind() const { return world_.wind(); }

  // Setpoint injection at the attitude level (the Python module's and the
  // learning environment's "attitude-setpoint" action): from the next tick
  // this setpoint (its armed flag, thrust, attitude, rates, mode) goes up
  // the uplink in place of the position loop's, stamped now and carrying the
  // motion-capture attitude the loop forwards; the loop keeps running, so
  // its supervisor still follows the vehicle. Until cleared. The caller validates it (finite, unit quaternion, thrust >= 0).
  void overrideAttitudeSetpoint(const AttitudeSetpoint& sp) { override_ = sp; }
  void clearAttitudeOverride() { override_.reset(); }
  bool attitudeOverridden() const { return override_.has_value(); }

 private:
  SimulatedWorld world_;
  PredictorLoop predictor_;
  PositionLoop position_;
  UplinkDelay uplink_;
  TelemetryDelay<ImuSample> telemetry_;  // the onboard IMU on its way down (used when the predictor takes it)
  TelemetryDelay<UplinkEcho> echoes_;     // the vehicle's echo of the setpoint it flew, on its way down
  bool imu_telemetry_;
  AttitudeLoop attitude_;
  EscBank esc_;
  StateEstimate estimate_;
  AttitudeSetpoint setpoint_;
  RotorThrustSetpoint thrusts_;
  Eigen::VectorXd commands_;
  std::optional<AttitudeSetpoint> override_;
};

}  // namespace kestrel
