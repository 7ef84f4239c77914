#include "kestrel/chain/in_process_chain.hpp"

#include <cmath>

namespace kestrel {

InProcessChain::InProcessChain(const ChainConfig& c)
    : world_(c),  // its world part
      predictor_(c.predictor),
      position_(c.nominal, c.position, c.supervisor, c.sim.dt,
                static_cast<int>(std::lround(1.0 / (c.position_rate_hz * c.sim.dt)))),
      uplink_(c.uplink_delay_s, c.uplink_jitter_s, c.uplink_jitter_seed, c.sim.dt),
      telemetry_(c.telemetry_delay_s, c.sim.dt),
      imu_telemetry_(c.predictor.imu_telemetry),
      attitude_(c.nominal, c.estimator, c.attitude, c.sim.dt, c.allocation),
      esc_(c.esc, c.esc_thrust, c.esc_bank, c.nominal.rotorCount(), c.sim.dt) {
  position_.setSetpointMode(c.setpoint_mode);
}

void InProcessChain::step() {
  const SensorFrame& f = world_.sense();
  if (imu_telemetry_) {
    telemetry_.send(f.tick, ImuSample{f.t, f.imu.gyro, f.imu.specific_force});
    telemetry_.deliver(f.tick, [this](const ImuSample& s) { predictor_.addImu(s); });
  }
  estimate_ = predictor_.update(f.t, f.mocap);
  setpoint_ = position_.update(f.tick, estimate_);
  predictor_.addCommand(setpoint_);
  const AttitudeSetpoint& arrived = uplink_.push(setpoint_);
  thrusts_ = attitude_.update(f.imu, arrived, f.t, &world_.sim().state());
  commands_ = esc_.update(thrusts_, f.rotor_speed, 0.0, &f.rotor_power);
  world_.step(commands_);
}

}  // namespace kestrel
