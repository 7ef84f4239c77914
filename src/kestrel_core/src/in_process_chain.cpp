#include "kestrel/in_process_chain.hpp"

#include <cmath>

namespace kestrel {

InProcessChain::InProcessChain(const ChainConfig& c)
    : sim_(c.truth, c.sim),
      mocap_(c.mocap, c.sim.dt),
      predictor_(c.predictor),
      position_(c.nominal, c.position, c.supervisor, c.sim.dt,
                static_cast<int>(std::lround(1.0 / (c.position_rate_hz * c.sim.dt)))),
      uplink_(static_cast<size_t>(std::lround(c.uplink_delay_s / c.sim.dt)), AttitudeSetpoint{}),
      attitude_(c.nominal, c.estimator, c.attitude, c.sim.dt),
      esc_(c.esc, c.nominal.rotorCount(), c.sim.dt) {}

void InProcessChain::step() {
  const int64_t k = sim_.tick();
  const std::optional<PoseMeasurement> m = mocap_.update(k, sim_.state());
  estimate_ = predictor_.update(sim_.time(), m);
  setpoint_ = position_.update(k, estimate_);
  predictor_.addCommand(setpoint_);
  const AttitudeSetpoint& arrived = uplink_.push(setpoint_);
  thrusts_ = attitude_.update(sim_.imu(), arrived);
  commands_ = esc_.update(thrusts_, sim_.rotorSpeeds());
  sim_.step(commands_);
}

}  // namespace kestrel
