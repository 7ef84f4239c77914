#include "kestrel/chain/chain_config.hpp"

#include "kestrel/links/uplink_delay.hpp"
#include "kestrel/model/aerodynamics.hpp"
#include "kestrel/predictor/tracker_gains.hpp"

namespace kestrel {

FieldTable<ControllerConfig> ControllerConfig::positionFields() {
  using C = ControllerConfig;
  return FieldTable<C>()
      .nest("", &C::position, PdPositionParams::fields())
      .number("rate_hz", &C::position_rate_hz, between(1.0, 1e5))
      .choice("setpoint_mode", &C::setpoint_mode, kAttitudeSetpointModeNames, Need::kOptional);
}

FieldTable<ControllerConfig> ControllerConfig::escFields() {
  using C = ControllerConfig;
  return FieldTable<C>().nest("", &C::esc, EscSpeedParams::fields()).nest("", &C::esc_bank, EscBankParams::fields());
}

FieldTable<ChainConfig> ChainConfig::latencyFields() {
  using C = ChainConfig;
  return FieldTable<C>()
      .nest("mocap_", static_cast<MotionCaptureParams C::*>(&C::mocap),
            MotionCaptureParams::fields().subset({"rate_hz", "delay_s", "delay_jitter_s"}))
      .nest("", std::function<LinkDelays&(C&)>([](C& c) -> LinkDelays& { return c; }), LinkDelays::fields())
      .seed("jitter_seed", [](C& c) -> uint64_t& { return c.mocap.jitter_seed; });
}

void ChainConfig::validateLatency(ParamCheck& check) const {
  latencyFields().check(*this, check);
  const double dt = sim.dt;
  if (mocap.rate_hz > 1.0 / dt) check.inRange("mocap_rate_hz", mocap.rate_hz, 1.0, 1.0 / dt);  // one sample a tick
  if (telemetry_delay_s < dt) check.inRange("telemetry_delay_s", telemetry_delay_s, dt, 1.0);
  // A setpoint is up to one position period old when issued and reaches the
  // attitude loop after the uplink: older than that is a lost uplink
  // (setpoint_loss.hpp), so the loss timeout must be longer.
  const double oldest = uplink_delay_s + uplink_jitter_s + 1.0 / position_rate_hz + dt;
  if (!(attitude.setpoint_loss.timeout_s > oldest))
    check.fail("uplink_delay_s", "plus uplink_jitter_s and a position period (" + std::to_string(oldest) +
                                     " s) must stay below attitude.setpoint_loss.timeout_s (" +
                                     std::to_string(attitude.setpoint_loss.timeout_s) + " s)");
}

void ControllerConfig::validate(ParamCheck& check, double dt) const {
  auto part = [&check](const char* name, const auto& validate) {
    ParamCheck p(name);
    validate(p);
    check.merge(p);
  };
  part("estimator", [&](ParamCheck& p) { estimator.validate(p); });
  part("attitude", [&](ParamCheck& p) { attitude.validate(p); });
  part("position", [&](ParamCheck& p) {
    positionFields().check(*this, p);
    if (position_rate_hz > 1.0 / dt) p.inRange("rate_hz", position_rate_hz, 1.0, 1.0 / dt);  // at most every tick
  });
  part("esc", [&](ParamCheck& p) {
    esc.validate(p);
    esc_bank.validate(p);
    if (esc_thrust_model) esc_thrust.validate(p);
  });
  part("predictor", [&](ParamCheck& p) { predictor.validate(p); });
  part("supervisor", [&](ParamCheck& p) { supervisor.validate(p); });
}

void ControllerConfig::derive(const VehicleParams& nominal, double dt) {
  estimator.gravity = nominal.gravity;
  predictor.dt = dt;
  predictor.mass = nominal.mass;
  predictor.gravity = nominal.gravity;
  // The predictor replays the rotor drag the position law compensates, so
  // its model error (the disturbance observer's estimate) is what neither
  // knows and is not cancelled twice.
  predictor.rotor_drag = position.drag_feed_forward ? rotorDragModel(nominal) : RotorDragModel{};
}

double ChainConfig::deliveredTotalLatency() const {
  if (uplink_jitter_s <= 0.0) return meanTotalLatency();
  // 200 s of setpoints: the mean to well under 0.1 ms.
  return mocap.delay_s + 0.5 * mocap.delay_jitter_s +
         meanFlownTransit(uplink_delay_s, uplink_jitter_s, uplink_jitter_seed, sim.dt, 200000);
}

void ChainConfig::derive() {
  ControllerConfig::derive(nominal, sim.dt);
  predictor.uplink_delay_s = meanUplinkDelay();  // the predictor acts for the mean uplink delay
  // kalman: the filter's gains for the motion capture's interval and the
  // stated noise figures (validated before: all > 0).
  predictor.deriveGains(1.0 / mocap.rate_hz);
}

}  // namespace kestrel
