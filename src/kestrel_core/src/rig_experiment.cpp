#include "kestrel/rig_experiment.hpp"

#include <cmath>

#include "kestrel/attitude_loop.hpp"
#include "kestrel/euler_angles.hpp"
#include "kestrel/simulator.hpp"

namespace kestrel {

RigExperimentResult runRigExperiment(const VehicleParams& truth, const VehicleParams& nominal,
                                     const ComplementaryFilterParams& estimator, const AttitudeLawParams& laws,
                                     AttitudeLawType law, const EscSpeedParams& esc, const EscThrustParams& esc_thrust,
                                     const RigExperimentParams& p) {
  SimulatorOptions o;
  o.dt = p.dt;
  o.constrained_rig = true;
  o.initial_position = {0.0, 0.0, 1.0};
  o.initial_pitch = p.initial_pitch;
  Simulator sim(truth, o);
  AttitudeLawParams l = laws;
  l.law = law;
  AttitudeLoop attitude(nominal, estimator, l, p.dt, AllocationMode::kMinimumThrust);
  EscBankParams bank;
  bank.mode = EscMode::kOpenLoop;  // the AR.Drone's stock map, as on seed 002's rig
  EscBank escs(esc, esc_thrust, bank, nominal.rotorCount(), p.dt);
  AttitudeSetpoint sp;
  sp.armed = true;  // level, zero yaw; the collective is the allocator's
  RigExperimentResult r;
  const double band = p.band_fraction * std::abs(p.initial_pitch);
  const long n = std::lround(p.duration / p.dt);
  double last_outside = 0.0;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * p.dt;
    const double pitch = eulerFromQuaternion(sim.state().attitude).y();
    if (std::abs(pitch) > band) last_outside = t;
    if (pitch * p.initial_pitch < 0.0) r.overshoot_deg = std::max(r.overshoot_deg, std::abs(pitch) * 180.0 / M_PI);
    if (k % 10 == 0) {
      r.t.push_back(t);
      r.pitch_deg.push_back(pitch * 180.0 / M_PI);
    }
    const RotorThrustSetpoint thrusts = attitude.update(sim.imu(), sp);
    const Eigen::VectorXd& cmd = escs.update(thrusts, sim.rotorSpeeds());
    r.peak_command = std::max(r.peak_command, cmd.maxCoeff());
    sim.step(cmd);
  }
  r.settling_time = last_outside < p.duration - 1.0 ? last_outside : -1.0;
  return r;
}

}  // namespace kestrel
