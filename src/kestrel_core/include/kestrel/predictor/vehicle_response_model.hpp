// What the vehicle does with a command from the position controller, as the
// offboard side models it ([schoellig2021]: the predictor replays the issued
// commands through it).
//
// Collective thrust follows the command with a first-order lag (rotor
// response). Attitude follows with a first-order lag (the onboard attitude
// loop), stepped as a normalised linear blend towards the target (the same
// first-order response as slerp to O(k^2), far cheaper). The command's body
// rate feed-forward (flatness, [multicopter_tutorial]) is part of the command: the
// attitude loop tracks a turning reference without the lag a step would see,
// so the target is the commanded attitude advanced by (tau - tau_ff) omega_ff:
// a first-order lag towards it follows a constant-rate turn tau_ff behind.
// tau_ff is the onboard loop's residual lag on a feed-forward turn (the
// feed-forward torque itself goes through the rotors' response).
// The output is the specific acceleration R e3 T / m (world).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kestrel/common/param_check.hpp"

namespace kestrel {

struct VehicleResponseParams {
  double dt{0.001};                    // step [s]
  double thrust_time_constant{0.03};   // [s]
  double attitude_time_constant{0.06}; // [s]
  double feedforward_lag{0.0};         // tau_ff [s], in [0, attitude_time_constant]
  double mass{1.0};                    // [kg]
  void validate(ParamCheck& check, const std::string& prefix) const;
};

// A command as the model steps towards it (made once per command by
// VehicleResponseModel::command, not per step).
struct ResponseCommand {
  double thrust{0.0};  // collective [N]
  Eigen::Quaterniond target{Eigen::Quaterniond::Identity()};  // the attitude the lag steers to
};

struct ResponseState {
  double thrust{0.0};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
};

class VehicleResponseModel {
 public:
  explicit VehicleResponseModel(const VehicleResponseParams& p);
  // One step of dt towards the command (nullptr: none yet, thrust decays to
  // zero and the attitude is held); returns the specific acceleration
  // R e3 T / m after the step [m/s^2].
  Eigen::Vector3d step(ResponseState& s, const ResponseCommand* c) const;
  // A command of collective thrust [N], attitude and body-rate feed-forward
  // [rad/s]: its target is the attitude advanced along the feed-forward
  // rate by tau - tau_ff.
  ResponseCommand command(double thrust, const Eigen::Quaterniond& attitude,
                          const Eigen::Vector3d& angular_velocity) const;
  const VehicleResponseParams& params() const { return p_; }

 private:
  VehicleResponseParams p_;
  double k_thrust_;
  double k_attitude_;
};

}  // namespace kestrel
