#include "kestrel/eval/rig_experiment.hpp"

#include <cmath>
#include <stdexcept>

#include "kestrel/attitude/attitude_loop.hpp"
#include "kestrel/common/euler_angles.hpp"
#include "kestrel/sim/simulator.hpp"

namespace kestrel {

RigExperimentResult runRigExperiment(const ChainConfig& c, AttitudeLawType law, const RigExperimentParams& p) {
  if (!c.sim.constrained_rig || c.sim.initial_pitch == 0.0)
    throw std::invalid_argument("rig experiment: needs scenario.constrained_rig and a non-zero initial pitch");
  Simulator sim(c.truth, c.sim);
  AttitudeLawParams l = c.attitude;
  l.law = law;
  AttitudeLoop attitude(c.nominal, c.estimator, l, c.sim.dt, c.allocation);
  EscBank escs(c.esc, c.esc_thrust, c.esc_bank, c.nominal.rotorCount(), c.sim.dt);
  AttitudeSetpoint sp;
  sp.armed = true;  // level, zero yaw; with minimum_thrust the collective is the allocator's
  sp.thrust = c.allocation == AllocationMode::kMinimumThrust ? 0.0 : c.nominal.mass * c.nominal.gravity;
  const double initial_pitch = c.sim.initial_pitch;
  const double dt = c.sim.dt;
  RigExperimentResult r;
  const double band = p.band_fraction * std::abs(initial_pitch);
  const long n = std::lround(p.duration / dt);
  double last_outside = 0.0;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double pitch = eulerFromQuaternion(sim.state().attitude).y();
    if (std::abs(pitch) > band) last_outside = t;
    if (pitch * initial_pitch < 0.0) r.overshoot_deg = std::max(r.overshoot_deg, std::abs(pitch) * 180.0 / M_PI);
    if (k % 10 == 0) {
      r.t.push_back(t);
      r.pitch_deg.push_back(pitch * 180.0 / M_PI);
    }
    const RotorThrustSetpoint thrusts = attitude.update(sim.imu(), sp, t, &sim.state());
    const Eigen::VectorXd& cmd = escs.update(thrusts, sim.rotorSpeeds());
    r.peak_command = std::max(r.peak_command, cmd.maxCoeff());
    sim.step(cmd);
  }
  r.settling_time = last_outside < p.duration - 1.0 ? last_outside : -1.0;
  return r;
}

}  // namespace kestrel
