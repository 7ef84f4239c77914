// The offboard position loop: flight supervisor (and an optional scripted
// mission) producing the reference, the PD law producing collective thrust
// and attitude. Runs every `decimation` ticks and holds its output between.
#pragma once
#include <memory>
#include <optional>

#include "kestrel/position/disturbance_filter.hpp"
#include "kestrel/supervisor/flight_supervisor.hpp"
#include "kestrel/common/loop_messages.hpp"
#include "kestrel/supervisor/mission.hpp"
#include "kestrel/position/position_control.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

class PositionLoop {
 public:
  PositionLoop(const VehicleParams& nominal, const PdPositionParams& law, const SupervisorParams& sup, double dt,
               int decimation);

  void setMission(const MissionParams& m) { mission_.emplace(m); }
  // How the command goes to the vehicle (loop_messages.hpp); default attitude + thrust.
  void setSetpointMode(AttitudeSetpointMode m) { setpoint_mode_ = m; }

  // The node restarted in flight (FlightSupervisor::resumeInFlight): the
  // supervisor holds where the vehicle is and the mission, if any, is
  // dropped (it starts with a takeoff).
  CommandResult resumeInFlight(const StateEstimate& x);

  // The position law's tunable gains and the disturbance filter's settings
  // from the next position tick (live tuning, PdPositionCore::retune): the
  // law's integral and the filter's state are kept, the supervisor and its
  // envelope are untouched. No allocation. The caller validates first.
  void retune(const PdPositionParams& p);
  const PositionLaw& law() const { return *law_; }

  // Called every tick with the (predicted) state for tick k.
  AttitudeSetpoint update(int64_t tick, const StateEstimate& x);

  FlightSupervisor& supervisor() { return supervisor_; }
  const FlightSupervisor& supervisor() const { return supervisor_; }
  const MissionSequencer* mission() const { return mission_ ? &*mission_ : nullptr; }
  // The time the supervisor's current reference is for (see update()).
  double referenceTime() const { return reference_time_; }

 private:
  FlightSupervisor supervisor_;
  std::unique_ptr<PositionLaw> law_;
  std::optional<MissionSequencer> mission_;
  double dt_;
  int decimation_;
  AttitudeSetpoint held_;
  bool have_estimate_{true};  // the last position tick had a valid estimate
  ThrustCommand last_cmd_;
  double reference_time_{0.0};
  DisturbanceFilter disturbance_;
  AttitudeSetpointMode setpoint_mode_{AttitudeSetpointMode::kAttitudeThrust};
};

}  // namespace kestrel
