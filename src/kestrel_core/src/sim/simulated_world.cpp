#include "kestrel/sim/simulated_world.hpp"

namespace kestrel {

void WorldConfig::validate(ParamCheck& check) const {
  ParamCheck t("truth"), w("wind"), i("imu"), m("mocap"), f("rotor_feedback");
  t.merge(truth.validate());
  sim.validate(check);
  wind.validate(w);
  imu.validate(i, sim.dt);
  mocap.validate(m, sim.dt);
  rotor_feedback.validate(f);
  for (const ParamCheck* c : {&t, &w, &i, &m, &f}) check.merge(*c);
}

SimulatedWorld::SimulatedWorld(const WorldConfig& c)
    : sim_(c.truth, c.sim),
      wind_model_(c.wind, c.sim.dt),
      imu_(c.imu, c.sim.dt),
      mocap_(c.mocap, c.sim.dt),
      rotor_feedback_(c.rotor_feedback) {
  // Sized once: measuring into them never allocates.
  frame_.rotor_speed.setZero(sim_.rotorSpeeds().size());
  frame_.rotor_power.setZero(sim_.rotorSpeeds().size());
}

const SensorFrame& SimulatedWorld::sense() {
  if (frame_.tick == sim_.tick()) return frame_;
  frame_.tick = sim_.tick();
  frame_.t = sim_.time();
  frame_.imu = imu_.measure(sim_.imu());
  frame_.mocap = mocap_.update(sim_.tick(), sim_.state());
  rotor_feedback_.measure(sim_.rotorSpeeds(), sim_.rotorPower(), frame_.rotor_speed, frame_.rotor_power);
  return frame_;
}

void SimulatedWorld::step(const Eigen::VectorXd& motor_commands) {
  sense();  // every tick is sensed exactly once, so noise streams never shift
  wind_ = wind_model_.update(sim_.time());
  sim_.step(motor_commands, wind_);
}

}  // namespace kestrel
