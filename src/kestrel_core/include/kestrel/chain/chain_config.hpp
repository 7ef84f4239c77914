// One flight's configuration, composed of its three parts: the world the
// simulator runs (WorldConfig: the true vehicle, wind, sensors), the link
// delays between the vehicle and the ground (LinkDelays), and the gains and
// limits of every loop (ControllerConfig), plus the nominal vehicle the
// controllers believe in. The loader fills the parts; derive() is the one
// place where values that follow from other parameters are set (the
// predictor's step, mass and mean uplink delay, the estimator's gravity), so
// no node or runner computes them again.
#pragma once
#include <cstdint>

#include "kestrel/attitude/attitude_estimator.hpp"
#include "kestrel/attitude/law_registry.hpp"
#include "kestrel/attitude/mixer.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/esc/esc_bank.hpp"
#include "kestrel/esc/esc_speed_loop.hpp"
#include "kestrel/esc/esc_thrust_loop.hpp"
#include "kestrel/links/link_delays.hpp"
#include "kestrel/position/position_control.hpp"
#include "kestrel/predictor/predictor.hpp"
#include "kestrel/sim/simulated_world.hpp"
#include "kestrel/supervisor/flight_supervisor.hpp"

namespace kestrel {

struct ControllerConfig {
  ComplementaryFilterParams estimator;
  AttitudeLawParams attitude;  // every law's gains and the one that flies
  AllocationMode allocation{AllocationMode::kPriority};
  PdPositionParams position;
  double position_rate_hz{100.0};
  AttitudeSetpointMode setpoint_mode{AttitudeSetpointMode::kAttitudeThrust};
  EscSpeedParams esc;
  EscBankParams esc_bank;
  EscThrustParams esc_thrust;    // thrust mode (esc.thrust_model)
  bool esc_thrust_model{false};  // esc_thrust was configured (required by the thrust mode)
  PredictorParams predictor;
  SupervisorParams supervisor;
  // A controllers file's position and esc sections each fill two structs.
  static FieldTable<ControllerConfig> positionFields();  // position law + rate_hz, setpoint_mode
  static FieldTable<ControllerConfig> escFields();       // speed loop + bank (mode, failsafe, watchdog)
  // What the loops take from the vehicle the controllers believe in and the tick.
  void derive(const VehicleParams& nominal, double dt);
  // Every loop's parameters, each under its section's name (estimator.k_p, esc.thrust_model.kp, ...).
  void validate(ParamCheck& check, double dt) const;
};

struct ChainConfig : WorldConfig, LinkDelays, ControllerConfig {
  VehicleParams nominal;  // what the controllers and the predictor believe

  // Mean delays of the jittery links (uniform jitter adds half its width) [s].
  double meanUplinkDelay() const { return uplink_delay_s + 0.5 * uplink_jitter_s; }
  double meanTotalLatency() const { return mocap.delay_s + 0.5 * mocap.delay_jitter_s + meanUplinkDelay(); }
  // The latency the vehicle's commands act with: the mean motion-capture
  // delay plus the mean transit of the setpoints flown (meanFlownTransit:
  // with uplink jitter, below meanUplinkDelay, since an overtaken setpoint
  // is never flown). What the predictor's measured figure should read.
  double deliveredTotalLatency() const;
  // Sets what follows from the parts (call after changing any of them).
  void derive();
  // The latency block (links file or scenario): the motion-capture timing
  // (mocap_rate_hz, mocap_delay_s, mocap_delay_jitter_s), the link delays and
  // jitter_seed; and its limits, which also depend on the tick length.
  static FieldTable<ChainConfig> latencyFields();
  void validateLatency(ParamCheck& check) const;
};

}  // namespace kestrel
