// The gains of every attitude law, which one flies, and the factory that
// builds a law by type (so the loop can switch laws in flight).
#pragma once
#include <memory>

#include "kestrel/attitude/laws/backstepping_law.hpp"
#include "kestrel/attitude/laws/euler_pid_law.hpp"
#include "kestrel/attitude/laws/geometric_law.hpp"
#include "kestrel/attitude/laws/indi_law.hpp"
#include "kestrel/attitude/laws/quaternion_pd_law.hpp"
#include "kestrel/attitude/laws/reduced_attitude_law.hpp"
#include "kestrel/attitude/laws/sliding_mode_law.hpp"
#include "kestrel/attitude/setpoint_loss.hpp"

namespace kestrel {

struct AttitudeLawParams {
  AttitudeLawType law{AttitudeLawType::kQuaternionPd};
  QuaternionPdParams quaternion_pd;
  EulerPidParams euler_pid;
  BacksteppingParams backstepping;
  SlidingModeParams sliding_mode;
  GeometricParams geometric;
  ReducedAttitudeParams reduced_attitude;
  IndiParams indi;
  // What the loop flies when its setpoints stop, whichever law flies (setpoint_loss.hpp).
  SetpointLossParams setpoint_loss;
  void validate(ParamCheck& check) const;  // every law's gains, whichever flies, and setpoint_loss
  // The gains live tuning may change (AttitudeLoop::retune applies them),
  // each law's fields() under its prefix (quaternion_pd_natural_frequency,
  // ...): every law's whole table except indi's, whose filter and actuator
  // settings stay as built (its natural_frequency, damping, max_rate only).
  static FieldTable<AttitudeLawParams> tunableFields();
};

std::unique_ptr<AttitudeLaw> makeAttitudeLaw(AttitudeLawType type, const AttitudeLawParams& p,
                                             const Eigen::Matrix3d& inertia);

}  // namespace kestrel
