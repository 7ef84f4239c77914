// Onboard attitude estimate: the passive complementary filter on SO(3) with
// gyro-bias estimation ([multicopter_tutorial], after Mahony et al.):
//   q_dot = 1/2 q (x) (gyro - b + k_P w_mes),  b_dot = -k_I w_mes,
//   w_mes = v_meas x v_est (gravity direction from the accelerometer, trusted
//           only while its norm is close to g, and only while no
//           motion-capture attitude is fresh: in accelerating flight a
//           multirotor's accelerometer reads its thrust axis, not gravity)
//         + k_mocap / k_P * e_mocap   (source imu_mocap)
// e_mocap is the rotation vector from the filter's own estimate at the
// motion-capture sample's time stamp (kept in a short history, so the
// measurement's delay does not bias it) to the measured attitude. The
// accelerometer sees roll and pitch only, so yaw and the z gyro bias are
// observable only with the motion-capture attitude.
// Sources: imu (gyro + accelerometer), imu_mocap (plus motion-capture
// attitude), truth (the simulator's attitude and rate, for comparison).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <utility>
#include <vector>
#include <string>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/enum_names.hpp"
#include "kestrel/common/param_check.hpp"

namespace kestrel {

enum class AttitudeSource { kImu, kImuMocap, kTruth };
inline constexpr EnumNames<AttitudeSource, 3> kAttitudeSourceNames{{{{AttitudeSource::kImu, "imu"}, {AttitudeSource::kImuMocap, "imu_mocap"}, {AttitudeSource::kTruth, "truth"}}}};
inline const char* toString(AttitudeSource s) { return kAttitudeSourceNames.toString(s); }

struct ComplementaryFilterParams {
  AttitudeSource source{AttitudeSource::kImuMocap};
  double k_p{0.2};            // accelerometer correction [rad/s]
  double k_i{0.02};           // bias gain [rad/s^2]; 0 disables bias estimation
  double k_mocap{1.0};        // motion-capture attitude correction [rad/s]
  double accel_gate{0.15};    // use accel only when | |a|/g - 1 | < gate
  double gravity{9.81};
  double history_s{0.25};     // how far back the estimate is kept for delayed samples [s]
  void validate(ParamCheck& check) const;
  static FieldTable<ComplementaryFilterParams> fields();  // names, limits, units (field_table.hpp)
};

class ComplementaryFilter {
 public:
  explicit ComplementaryFilter(const ComplementaryFilterParams& p) : p_(p) {}

  void reset(const Eigen::Quaterniond& q) {
    q_ = q.normalized();
    bias_.setZero();
    history_count_ = 0;
    mocap_error_.setZero();
    initialised_ = true;
  }
  // One IMU sample at time t. Before the first reset, the filter levels
  // itself from the accelerometer with the given initial yaw.
  void update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force, double dt, double t = 0.0,
              double initial_yaw = 0.0);
  // A motion-capture attitude measured at `stamp` (source imu_mocap; ignored
  // otherwise, or when older than the history or not newer than the last).
  void addAttitudeMeasurement(const Eigen::Quaterniond& attitude, double stamp);

  const Eigen::Quaterniond& attitude() const { return q_; }
  const Eigen::Vector3d& gyroBias() const { return bias_; }
  Eigen::Vector3d angularVelocity(const Eigen::Vector3d& gyro) const { return gyro - bias_; }
  bool initialised() const { return initialised_; }
  const ComplementaryFilterParams& params() const { return p_; }

 private:
  ComplementaryFilterParams p_;
  Eigen::Quaterniond q_{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d bias_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d mocap_error_{Eigen::Vector3d::Zero()};  // held until the next sample [rad]
  double last_mocap_stamp_{-1e300};
  // (t, q) of past updates, a ring buffer sized once on the first update
  // (history_s / dt + 2 entries): no allocation in the 1 kHz loop.
  std::vector<std::pair<double, Eigen::Quaterniond>> history_;
  size_t history_oldest_{0}, history_count_{0};
  const std::pair<double, Eigen::Quaterniond>& historyAt(size_t i) const {  // 0 = oldest
    return history_[(history_oldest_ + i) % history_.size()];
  }
  bool initialised_{false};
};

}  // namespace kestrel
