// The ESCs of a vehicle: one loop per rotor, per-rotor thrust setpoints and
// measured rotor speeds in, motor commands out. Modes:
//   open_loop: thrust -> command through the identified static map
//              (w = sqrt(T / k_F), then the command map), as a stock ESC;
//   speed:     the PI speed loop of EscSpeedLoop;
//   thrust:    the thrust PI of EscThrustLoop on the thrust estimated from
//              rotor speed and electrical power ([multicopter_tutorial]).
// A watchdog acts when the thrust setpoint is older than its timeout, with
// the configured failsafe: stop (motors off), idle, or descend: from the last
// fresh setpoint the thrust ramps down to descent_thrust_ratio of it over
// descent_ramp_s and stays there (a slow descent from hover, open loop: the
// ESC knows no height) until descent_s after the trip, then the motors stop.
// It releases as soon as a fresh setpoint arrives; while descending the
// loops keep their state, so the return is continuous.
#pragma once
#include <string>
#include <vector>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/enum_names.hpp"
#include "kestrel/esc/esc_speed_loop.hpp"
#include "kestrel/esc/esc_thrust_loop.hpp"
#include "kestrel/common/loop_messages.hpp"

namespace kestrel {

enum class EscMode { kOpenLoop, kSpeed, kThrust };
enum class EscFailsafe { kStop, kIdle, kDescend };
inline constexpr EnumNames<EscMode, 3> kEscModeNames{{{{EscMode::kOpenLoop, "open_loop"}, {EscMode::kSpeed, "speed"}, {EscMode::kThrust, "thrust"}}}};
inline constexpr EnumNames<EscFailsafe, 3> kEscFailsafeNames{
    {{{EscFailsafe::kStop, "stop"}, {EscFailsafe::kIdle, "idle"}, {EscFailsafe::kDescend, "descend"}}}};
inline const char* toString(EscMode m) { return kEscModeNames.toString(m); }
inline const char* toString(EscFailsafe f) { return kEscFailsafeNames.toString(f); }
inline bool parseEscMode(const std::string& s, EscMode& m) { return kEscModeNames.parse(s, m); }

struct EscBankParams {
  EscMode mode{EscMode::kSpeed};
  double watchdog_timeout_s{0.05};
  EscFailsafe failsafe{EscFailsafe::kStop};
  // failsafe descend: the share of the last fresh thrust flown while
  // descending, reached over descent_ramp_s; the motors stop descent_s after
  // the trip.
  double descent_thrust_ratio{0.97};
  double descent_ramp_s{0.3};
  double descent_s{3.0};
  void validate(ParamCheck& check) const;
  static FieldTable<EscBankParams> fields();  // names, limits, units (field_table.hpp)
};

class EscBank {
 public:
  EscBank(const EscSpeedParams& loop, const EscThrustParams& thrust, const EscBankParams& bank, size_t rotors,
          double dt);

  // setpoint_age: how long ago the thrust setpoint was issued [s];
  // rotor_power: measured electrical power per rotor [W] (needed by the
  // thrust mode; nullptr reads as zero). Returns the motor commands (kept in
  // the bank: no allocation per tick).
  const Eigen::VectorXd& update(const RotorThrustSetpoint& sp, const Eigen::VectorXd& rotor_speeds,
                                double setpoint_age = 0.0, const Eigen::VectorXd* rotor_power = nullptr);
  const std::vector<EscOutput>& outputs() const { return last_; }
  bool watchdogTripped() const { return tripped_; }
  // Tripped with failsafe descend, and still descending (not yet stopped).
  bool descending() const { return descending_; }
  const EscBankParams& params() const { return bank_; }

 private:
  EscOutput openLoop(double thrust, bool armed) const;

  EscSpeedParams loop_params_;
  EscBankParams bank_;
  std::vector<EscSpeedLoop> loops_;
  std::vector<EscThrustLoop> thrust_loops_;
  std::vector<EscOutput> last_;
  Eigen::VectorXd commands_;
  double dt_;
  bool tripped_{false};
  bool descending_{false};
  RotorThrustSetpoint held_;  // the last fresh setpoint (failsafe descend flies from it)
};

}  // namespace kestrel
