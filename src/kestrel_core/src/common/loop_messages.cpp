#include "kestrel/common/loop_messages.hpp"

namespace kestrel {

const char* toString(AttitudeSetpointMode m) {
  return m == AttitudeSetpointMode::kAttitudeThrust ? "attitude_thrust" : "thrust_vector_yaw";
}

bool parseAttitudeSetpointMode(const std::string& s, AttitudeSetpointMode& m) {
  if (s == "attitude_thrust") m = AttitudeSetpointMode::kAttitudeThrust;
  else if (s == "thrust_vector_yaw") m = AttitudeSetpointMode::kThrustVectorYaw;
  else return false;
  return true;
}

}  // namespace kestrel
