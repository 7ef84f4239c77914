// One interface for the onboard attitude control laws: estimated attitude
// and body rate plus the reference in, body torque out. Every law is a class
// of its own file with a parameter struct; AttitudeLawParams holds the gains
// of all of them so that the loop can switch laws in flight.
//
// Inputs are checked before any law sees them: a non-finite number or a
// quaternion far from unit norm is refused (ok = false, zero torque), so no
// law ever returns a NaN torque.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "kestrel/common/enum_names.hpp"
#include "kestrel/common/param_check.hpp"

namespace kestrel {

struct AttitudeReference {
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};      // feed-forward, desired body frame [rad/s]
  Eigen::Vector3d angular_acceleration{Eigen::Vector3d::Zero()};  // feed-forward, desired body frame [rad/s^2]
};

enum class AttitudeLawType { kQuaternionPd, kEulerPid, kBackstepping, kSlidingMode, kGeometric, kReducedAttitude, kIndi };
// "quaternion_pd", "euler_pid", "backstepping", "sliding_mode", "geometric", "reduced_attitude", "indi".
inline constexpr EnumNames<AttitudeLawType, 7> kAttitudeLawNames{{{{AttitudeLawType::kQuaternionPd, "quaternion_pd"}, {AttitudeLawType::kEulerPid, "euler_pid"}, {AttitudeLawType::kBackstepping, "backstepping"}, {AttitudeLawType::kSlidingMode, "sliding_mode"}, {AttitudeLawType::kGeometric, "geometric"}, {AttitudeLawType::kReducedAttitude, "reduced_attitude"}, {AttitudeLawType::kIndi, "indi"}}}};
inline const char* toString(AttitudeLawType t) { return kAttitudeLawNames.toString(t); }
inline bool parseAttitudeLaw(const std::string& name, AttitudeLawType& t) { return kAttitudeLawNames.parse(name, t); }
inline std::string attitudeLawNames() { return kAttitudeLawNames.list(); }
inline std::vector<AttitudeLawType> allAttitudeLaws() {
  std::vector<AttitudeLawType> all;
  for (const auto& e : kAttitudeLawNames.entries()) all.push_back(e.first);
  return all;
}

struct AttitudeLawOutput {
  Eigen::Vector3d torque{Eigen::Vector3d::Zero()};  // body [N m]
  bool ok{true};                                    // false: inputs refused, torque zero
};

class AttitudeLaw {
 public:
  virtual ~AttitudeLaw() = default;
  virtual AttitudeLawType type() const = 0;

  // dt: loop period [s]; unallocated: the torque the mixer could not produce
  // last tick (body, N m), so integrators stop winding up against it.
  AttitudeLawOutput update(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& angular_velocity,
                           const AttitudeReference& ref, double dt,
                           const Eigen::Vector3d& unallocated = Eigen::Vector3d::Zero());
  // Clears integrators and filters (a law taking over in flight starts clean).
  virtual void reset() {}
  // The body torque the rotors produce now [N m] (measured rotor speeds or an
  // actuator model, attitude_loop.hpp), for the next update only: read by
  // the incremental law (indi), ignored by the others. A non-finite value
  // makes that update refuse its inputs (for a law that reads it).
  void setAchievedTorque(const Eigen::Vector3d& torque) {
    achieved_ = torque;
    achieved_given_ = true;
  }
  virtual bool usesAchievedTorque() const { return false; }

 protected:
  // The achieved torque given for this update, or nullptr.
  const Eigen::Vector3d* achievedTorque() const { return achieved_given_ ? &achieved_ : nullptr; }
  virtual Eigen::Vector3d compute(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, const AttitudeReference& ref,
                                  double dt, const Eigen::Vector3d& unallocated) = 0;

 private:
  Eigen::Vector3d achieved_{Eigen::Vector3d::Zero()};
  bool achieved_given_{false};
};

}  // namespace kestrel
