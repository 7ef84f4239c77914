// Historical name of the motor model: RotorModel(motor).step(speed, command,
// dt) advances one rotor speed. See motor_model.hpp for the three motor types.
#pragma once
#include "kestrel/motor_model.hpp"

namespace kestrel {

using RotorModel = MotorModel;

}  // namespace kestrel
