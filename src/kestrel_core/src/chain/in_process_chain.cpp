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
      echoes_(c.telemetry_delay_s, c.sim.dt),
      imu_telemetry_(c.predictor.imu_telemetry),
      attitude_(c.nominal, c.estimator, c.attitude, c.sim.dt, c.allocation),
      esc_(c.esc, c.esc_thrust, c.esc_bank, c.nominal.rotorCount(), c.sim.dt) {
  position_.setSetpointMode(c.setpoint_mode);
  // Sized once: the ticks copy into them without allocating.
  thrusts_.thrust.setZero(static_cast<Eigen::Index>(c.nominal.rotorCount()));
  commands_.setZero(static_cast<Eigen::Index>(c.nominal.rotorCount()));
}

namespace {

// Tells the observer (if any) that a stage begins, and that it ended when
// this goes out of scope.
class StageScope {
 public:
  StageScope(ChainStageObserver* o, ChainStage s) : observer_(o), stage_(s) {
    if (observer_) observer_->begin(stage_);
  }
  ~StageScope() {
    if (observer_) observer_->end(stage_);
  }
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

 private:
  ChainStageObserver* observer_;
  ChainStage stage_;
};

}  // namespace

void InProcessChain::step(ChainStageObserver* observer) {
  const SensorFrame* f = nullptr;
  {
    StageScope s(observer, ChainStage::kSensors);
    f = &world_.sense();
  }
  if (imu_telemetry_) {
    StageScope s(observer, ChainStage::kTelemetry);
    telemetry_.send(f->tick, ImuSample{f->t, f->imu.gyro, f->imu.specific_force});
    telemetry_.deliver(f->tick, [this](const ImuSample& sample) { predictor_.addImu(sample); });
  }
  {
    StageScope s(observer, ChainStage::kPredictor);
    echoes_.deliver(f->tick, [this](const UplinkEcho& e) { predictor_.addEcho(e); });
    estimate_ = predictor_.update(f->t, f->mocap);
  }
  {
    StageScope s(observer, ChainStage::kPosition);
    setpoint_ = position_.update(f->tick, estimate_);
    if (override_) {
      // The injected command, issued now, with the motion-capture attitude
      // the position loop forwards for the onboard estimator.
      AttitudeSetpoint sp = *override_;
      sp.stamp = setpoint_.stamp;
      sp.mocap_valid = setpoint_.mocap_valid;
      sp.mocap_stamp = setpoint_.mocap_stamp;
      sp.mocap_attitude = setpoint_.mocap_attitude;
      setpoint_ = sp;
    }
  }
  {
    StageScope s(observer, ChainStage::kPredictor);
    predictor_.addCommand(setpoint_);
  }
  const AttitudeSetpoint* arrived = nullptr;
  {
    StageScope s(observer, ChainStage::kUplink);
    arrived = &uplink_.push(setpoint_);
  }
  {
    StageScope s(observer, ChainStage::kAttitude);
    thrusts_ = attitude_.update(f->imu, *arrived, f->t, &world_.sim().state(), &f->rotor_speed);
    thrusts_.echo = uplink_.echo(f->t);
  }
  {
    StageScope s(observer, ChainStage::kTelemetry);
    echoes_.send(f->tick, thrusts_.echo);
  }
  {
    StageScope s(observer, ChainStage::kEsc);
    commands_ = esc_.update(thrusts_, f->rotor_speed, 0.0, &f->rotor_power);
  }
  StageScope s(observer, ChainStage::kWorldStep);
  world_.step(commands_);
}

}  // namespace kestrel
