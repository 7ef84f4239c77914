// Motor + ESC power stage as the simulator sees it: a per-rotor command
// (AR.Drone "n", [ardrone_backstepping] eq. 3) in, rotor speed out. Three models:
//
//  ideal              the rotor turns at steadySpeed(command) at once.
//  first_order        the rotor lags towards steadySpeed(command) with separate
//                     up/down time constants, discretised exactly over a step
//                     (w1 = w* + (w0 - w*) exp(-dt / tau): no step-size limit).
//  electromechanical  a DC motor referred to the rotor shaft (gear included),
//                     voltage in, no winding inductance:
//                       V = clamp(command * volts_per_command, 0, voltage_max),
//                           V = 0 below command_min (stopped: windings shorted,
//                           so the back-EMF brakes the rotor)
//                       i = (V - k_e w) / R
//                       J_r w_dot = k_e i - k_M w^2 - b w   (k_t = k_e in SI units)
//                     with k_M the rotor's aerodynamic torque coefficient (the
//                     load) and b viscous friction; w is kept in [0, speed_max].
//                     Integrated with classical RK4 substeps, as many as make
//                     the step stable and accurate (|lambda| h <= 0.5 for the
//                     fastest linearised rate at speed_max, at least 4).
//
// The linear map w = speed_per_command * n + speed_at_zero_command (n in
// [command_min, command_max], 0 below) is the static map of ideal and
// first_order; the electromechanical static map is the equilibrium of its ODE,
//   k_e (V - k_e w) / R = k_M w^2 + b w,
// solved in closed form (positive root of a quadratic). commandForSpeed
// inverts the static map of every type.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <string>

#include "kestrel/common/enum_names.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"

namespace kestrel {

enum class MotorType { kIdeal, kFirstOrder, kElectromechanical };

// "ideal", "first_order", "electromechanical".
inline constexpr EnumNames<MotorType, 3> kMotorTypeNames{{{{MotorType::kIdeal, "ideal"}, {MotorType::kFirstOrder, "first_order"}, {MotorType::kElectromechanical, "electromechanical"}}}};
inline const char* motorTypeName(MotorType type) { return kMotorTypeNames.toString(type); }
inline bool parseMotorType(const std::string& name, MotorType& type) { return kMotorTypeNames.parse(name, type); }

// DC motor referred to the rotor shaft. Defaults: the AR.Drone on a 3S
// battery, see config/vehicles/ardrone.yaml for the derivation.
struct ElectromechanicalParams {
  double volts_per_command{11.1 / 500.0};  // [V per command unit]
  double voltage_max{11.1};                // supply (battery) voltage [V]
  double back_emf_constant{0.0175};        // k_e = k_t [V s/rad] = [N m/A]
  double resistance{1.0955949304};         // R, winding + ESC [ohm]
  double friction{1e-7};                   // b, viscous [N m s/rad]
  double speed_max{500.0};                 // hard speed limit [rad/s]
  // Fields are named "<prefix>.volts_per_command", ... (prefix e.g. "motor.electromechanical").
  void validate(ParamCheck& check, const std::string& prefix) const;
  static FieldTable<ElectromechanicalParams> fields();
};

struct MotorParams {
  MotorType type{MotorType::kFirstOrder};
  // Static map of ideal and first_order ([ardrone_backstepping] eq. 3).
  double speed_per_command{0.724};      // [rad/s per command unit]
  double speed_at_zero_command{125.9};  // [rad/s] (intercept of the linear map)
  double command_min{5.0};              // lowest command that keeps the motor turning
  double command_max{500.0};            // command at which speed (or voltage) saturates
  // first_order
  double time_constant_up{0.02};    // [s] lag when speeding up
  double time_constant_down{0.02};  // [s] lag when slowing down
  // electromechanical
  ElectromechanicalParams electromechanical;
  // The rotor this motor drives: its aerodynamic torque coefficient k_M
  // [N m s^2] and inertia J_r [kg m^2]. They belong to the vehicle:
  // VehicleParams::motorWithLoad() fills them from torque_coefficient and
  // rotor_inertia (loadVehicle and Simulator do so), so set them by hand only
  // for a MotorParams used on its own. Needed by the electromechanical type
  // (dynamics and static map) and by the shaft-power report of the others.
  double load_torque_coefficient{0.0};
  double rotor_inertia{0.0};

  double steadySpeed(double command) const;    // static map [rad/s], 0 when stopped
  double commandForSpeed(double speed) const;  // inverse of steadySpeed, clamped to the command range
  double maxSpeed() const { return steadySpeed(command_max); }
  double minSpeed() const { return steadySpeed(command_min); }
  // Electromechanical supply voltage for a command [V] (0 below command_min).
  double voltage(double command) const;
  // Static map of the linear (ideal / first_order) law, whatever `type` is.
  double linearSteadySpeed(double command) const;
  void validate(ParamCheck& check) const;  // fields "motor.*"
  // The command -> speed map and the lags: the keys a vehicle file's motor block
  // and an ESC block share.
  static FieldTable<MotorParams> mapFields();
};

// What one rotor's motor did over one step.
struct MotorOutput {
  double speed{0.0};             // at the end of the step [rad/s]
  double speed_derivative{0.0};  // mean over the step, (w1 - w0) / dt [rad/s^2]
  double voltage{0.0};           // applied voltage [V] (electromechanical; 0 otherwise)
  double current{0.0};           // at the end of the step [A] (electromechanical; 0 otherwise)
  // Electromechanical: V i at the end of the step, which is exactly
  // k_e i w (mechanical output) + i^2 R (copper loss). Other types have no
  // electrical model and report the power a lossless motor would draw: the
  // aerodynamic shaft power k_M w1^3 plus the mean rate of change of the
  // rotor's kinetic energy J_r (w1^2 - w0^2) / (2 dt).
  double electrical_power{0.0};  // [W]
};

class MotorModel {
 public:
  explicit MotorModel(const MotorParams& p);

  // Advances one rotor from `speed` over dt under a constant command.
  // extra_load: aerodynamic torque on the rotor beyond k_M w^2 (axial
  // inflow), held over the step [N m].
  MotorOutput advance(double speed, double command, double dt, double extra_load = 0.0) const;
  // Speed only.
  double step(double speed, double command, double dt) const { return advance(speed, command, dt).speed; }

  // Electromechanical right-hand side w_dot(w, V) [rad/s^2] (no limits applied).
  double acceleration(double speed, double voltage, double extra_load = 0.0) const;
  // RK4 substeps the electromechanical type uses for a step of length dt.
  int substeps(double dt) const;

  // The rotor's speed ODE under a constant command, for an integrator that
  // carries the rotor speeds with the body (simulator.hpp): first_order
  // (w* - w) / tau with tau by direction, electromechanical acceleration()
  // at the command's voltage; ideal has no speed state (0).
  double speedRate(double speed, double command, double extra_load = 0.0) const;
  // Substeps such an integrator needs per step of length dt: the fastest
  // linearised rate |lambda| times the substep at most 0.5 (at least 1).
  int coupledSubsteps(double dt) const;
  // Keeps a speed within the type's limits (electromechanical [0, speed_max]).
  double clampSpeed(double speed) const;
  // The step's report (voltage, current, power, mean w_dot) for a rotor that
  // went from speed0 to speed1 under the command; extra_load at speed1.
  MotorOutput output(double speed0, double speed1, double command, double dt, double extra_load = 0.0) const;

  const MotorParams& params() const { return p_; }

 private:
  MotorParams p_;
  double fastest_rate_{0.0};  // |d w_dot / d w| at speed_max [1/s]
  // 1 / R and 1 / J_r (inf when zero, as the divisions were; validation
  // refuses those for the electromechanical motor).
  double inverse_resistance_;
  double inverse_rotor_inertia_;
};

// The per-stage functions are defined here, inline: the simulator calls them
// for every rotor in every RK4 stage from another library, where an
// out-of-line call costs more than their arithmetic.

inline double MotorParams::linearSteadySpeed(double command) const {
  if (!(command >= command_min)) return 0.0;  // also catches NaN
  const double c = std::min(command, command_max);
  return speed_per_command * c + speed_at_zero_command;
}

inline double MotorParams::voltage(double command) const {
  if (!(command >= command_min)) return 0.0;  // stopped (also NaN)
  const double c = std::min(command, command_max);
  return std::clamp(c * electromechanical.volts_per_command, 0.0, electromechanical.voltage_max);
}

inline double MotorModel::acceleration(double speed, double voltage, double extra_load) const {
  const ElectromechanicalParams& e = p_.electromechanical;
  const double current = (voltage - e.back_emf_constant * speed) * inverse_resistance_;
  return (e.back_emf_constant * current - p_.load_torque_coefficient * speed * speed - e.friction * speed -
          extra_load) *
         inverse_rotor_inertia_;
}

inline double MotorModel::speedRate(double speed, double command, double extra_load) const {
  switch (p_.type) {
    case MotorType::kIdeal:
      return 0.0;
    case MotorType::kFirstOrder: {
      const double target = p_.steadySpeed(command);
      const double tau = target >= speed ? p_.time_constant_up : p_.time_constant_down;
      return (target - speed) / tau;
    }
    case MotorType::kElectromechanical:
      break;
  }
  return acceleration(speed, p_.voltage(command), extra_load);
}

inline double MotorModel::clampSpeed(double speed) const {
  if (p_.type == MotorType::kElectromechanical) return std::clamp(speed, 0.0, p_.electromechanical.speed_max);
  return speed;
}

}  // namespace kestrel
