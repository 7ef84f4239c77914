// Online estimate of the total loop latency (issue 7): the time from a
// command leaving the position controller to the motion-capture measurement
// of its effect arriving back (uplink delay + measurement delay).
//
// Command-response matching: the issued commands (collective thrust,
// attitude and its rate feed-forward) are passed through the predictor's
// vehicle-response model (vehicle_response_model.hpp, no delay) to a modelled
// horizontal acceleration, integrated to a modelled velocity v_c(t) kept at
// every tick. Each measurement's velocity (difference of consecutive
// positions, assigned to the midpoint of their arrival times) is compared
// with v_c(t - d) for every candidate delay d on a grid. (Since the
// measurements carry time stamps, the velocity is formed from the stamps and
// placed at its midpoint plus the mean measurement delay read off them: the
// estimate is the uplink delay from the command-response plus that mean.) Both are
// high-passed (second order: a constant acceleration bias of the model, e.g.
// a mass error, ramps the modelled velocity), and each candidate's cost is
// the residual after the best gain, min_k sum |v_m - k v_c(t - d)|^2 =
// S_mm - S_mc^2 / S_cc (sums with forgetting), so a thrust-scale error of
// the model does not move the minimum. The estimate is the minimising d,
// refined by a parabola through its neighbours. Only horizontal axes are
// used: the vertical acceleration carries the thrust model's error.
// A candidate curve without contrast (hover: nothing to match) reports no
// estimate.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "kestrel/common/param_check.hpp"
#include "kestrel/predictor/vehicle_response_model.hpp"

namespace kestrel {

struct LatencyEstimatorParams {
  VehicleResponseParams response;     // the predictor's response model; its dt is the tick [s]
  double max_delay_s{0.2};            // largest candidate [s]
  double resolution_s{0.001};         // candidate spacing [s]
  double highpass_time_constant_s{1.0};
  double averaging_time_s{10.0};      // forgetting of the residual mean square [s]
  double min_contrast{0.2};           // (mean - min) / mean of the curve needed to report
  void validate(ParamCheck& check) const;
};

class LatencyEstimator {
 public:
  explicit LatencyEstimator(const LatencyEstimatorParams& p);

  // The command the position controller holds from now on (issue time).
  void setCommand(double thrust, const Eigen::Quaterniond& attitude,
                  const Eigen::Vector3d& angular_velocity = Eigen::Vector3d::Zero());
  // Advance the response model by one tick to time t.
  void tick(double t);
  // A pose measurement: when it arrived, and its time stamp (when the pose
  // was true).
  void addMeasurement(double arrival_time, double stamp, const Eigen::Vector3d& position);

  // Total latency [s]; false while there is no estimate (too little
  // excitation or too few measurements).
  bool estimate(double& delay_s) const;

 private:
  Eigen::Vector2d modelledVelocityAt(double t) const;

  LatencyEstimatorParams p_;
  int candidates_;
  // Response model and its state.
  VehicleResponseModel response_;
  ResponseCommand command_;
  ResponseState state_;
  bool has_command_{false};
  // Modelled horizontal velocity at every tick, high-passed (ring buffer).
  std::vector<Eigen::Vector2d> velocity_;
  size_t head_{0};
  size_t filled_{0};
  Eigen::Vector2d v_model_{Eigen::Vector2d::Zero()};
  double t_{0.0};
  // High-pass states (two first-order stages, 2 axes): the measurement's
  // and the modelled velocity's; the sums of products per candidate.
  struct HighPass {
    Eigen::Vector2d in{Eigen::Vector2d::Zero()}, out1{Eigen::Vector2d::Zero()}, out2{Eigen::Vector2d::Zero()};
    Eigen::Vector2d apply(const Eigen::Vector2d& x, double T, double tau);
  };
  HighPass hp_meas_;
  HighPass hp_model_;
  double s_mm_{0.0};
  std::vector<double> s_mc_, s_cc_;
  mutable std::vector<double> cost_;  // filled by estimate()
  double weight_{0.0};
  bool have_last_{false};
  double last_stamp_{0.0};
  double measurement_delay_{0.0};  // mean arrival - stamp [s]
  double last_arrival_{0.0};
  long measurement_delay_count_{0};
  Eigen::Vector3d last_position_{Eigen::Vector3d::Zero()};
  int used_{0};
};

}  // namespace kestrel
