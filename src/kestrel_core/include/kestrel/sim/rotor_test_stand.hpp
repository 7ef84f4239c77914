// One motor and rotor on a thrust stand, held in an axial air stream: the
// bench on which a user identifies an ESC's constants (static thrust test at
// zero airspeed) and compares ESC modes (thrust steps, updrafts). The motor is
// the vehicle's MotorModel with its rotor load; thrust and aerodynamic
// torque come from RotorInflowModel when the vehicle's axial inflow is on
// (the stand's air stream only acts through it), k_F w^2 and k_M w^2
// otherwise. What the load cell reads is the true thrust.
#pragma once
#include "kestrel/model/motor_model.hpp"
#include "kestrel/model/rotor_inflow.hpp"
#include "kestrel/model/vehicle_params.hpp"

namespace kestrel {

class RotorTestStand {
 public:
  explicit RotorTestStand(const VehicleParams& truth);

  // Air stream along the rotor axis: v_c [m/s] is the rotor's axial velocity
  // relative to the air (< 0: an updraft, the air moving up through the disc).
  void setAxialVelocity(double v) { axial_velocity_ = v; }
  // Advances dt under a constant command; the aerodynamic load of the
  // start-of-step speed is held over the step (as the simulator does).
  void step(double command, double dt);
  void reset(double speed = 0.0);

  double speed() const { return speed_; }             // [rad/s]
  double electricalPower() const { return power_; }   // [W] (lossless shaft power for non-electrical motors)
  double thrust() const { return flow(speed_).thrust; }  // load cell [N]
  const MotorModel& motor() const { return motor_; }

 private:
  RotorAxialFlow flow(double w) const;

  MotorModel motor_;
  RotorInflowModel rotor_;
  bool inflow_;
  double thrust_coefficient_, torque_coefficient_;
  double axial_velocity_{0.0};
  double speed_{0.0};
  double power_{0.0};
};

}  // namespace kestrel
