#include "kestrel/attitude/attitude_law.hpp"

#include <cmath>

namespace kestrel {

const std::vector<AttitudeLawType>& allAttitudeLaws() {
  static const std::vector<AttitudeLawType> all = {AttitudeLawType::kQuaternionPd,  AttitudeLawType::kEulerPid,
                                                   AttitudeLawType::kBackstepping,  AttitudeLawType::kSlidingMode,
                                                   AttitudeLawType::kGeometric,     AttitudeLawType::kReducedAttitude};
  return all;
}

const char* toString(AttitudeLawType t) {
  switch (t) {
    case AttitudeLawType::kQuaternionPd:
      return "quaternion_pd";
    case AttitudeLawType::kEulerPid:
      return "euler_pid";
    case AttitudeLawType::kBackstepping:
      return "backstepping";
    case AttitudeLawType::kSlidingMode:
      return "sliding_mode";
    case AttitudeLawType::kGeometric:
      return "geometric";
    case AttitudeLawType::kReducedAttitude:
      return "reduced_attitude";
  }
  return "unknown";
}

bool parseAttitudeLaw(const std::string& name, AttitudeLawType& t) {
  for (const AttitudeLawType l : allAttitudeLaws())
    if (name == toString(l)) {
      t = l;
      return true;
    }
  return false;
}

std::string attitudeLawNames() {
  std::string s;
  for (const AttitudeLawType l : allAttitudeLaws()) s += (s.empty() ? "" : ", ") + std::string(toString(l));
  return s;
}

AttitudeLawOutput AttitudeLaw::update(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                      const AttitudeReference& ref, double dt, const Eigen::Vector3d& unallocated) {
  AttitudeLawOutput out;
  const bool finite = q.coeffs().allFinite() && w.allFinite() && ref.attitude.coeffs().allFinite() &&
                      ref.angular_velocity.allFinite() && ref.angular_acceleration.allFinite() &&
                      unallocated.allFinite() && std::isfinite(dt) && dt > 0.0;
  if (!finite || std::abs(q.norm() - 1.0) > 1e-3 || std::abs(ref.attitude.norm() - 1.0) > 1e-3) {
    out.ok = false;
    return out;
  }
  out.torque = compute(q, w, ref, dt, unallocated);
  if (!out.torque.allFinite()) {  // a law's own numerical trouble never reaches the mixer
    out.torque.setZero();
    out.ok = false;
  }
  return out;
}

}  // namespace kestrel
