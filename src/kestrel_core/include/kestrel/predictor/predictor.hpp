// Latency-compensating predictor ([schoellig2021], after the Flying Machine Arena):
// fuse each delayed pose measurement at its own time stamp with an
// alpha-beta-gamma filter whose prediction step replays the commands that
// were issued, then integrate forward to the moment the next command will
// act on the vehicle (now + uplink delay).
//
// The replay: a command issued at t acts from t + uplink_delay, through the
// vehicle's response (vehicle_response_model.hpp: first-order thrust lag,
// first-order attitude lag towards the command advanced by its rate
// feed-forward); translation is m a = R e3 T - m g e3 + m b (b the learnt
// model error), with ground contact; with the position law's drag
// feed-forward on, the replay carries the same rotor drag model
// (rotor_drag_model.hpp), so the model error is what neither knows.
// Noise model of the filter: constant-gain (alpha, beta, gamma) tracker on
// position, i.e. white position noise and a random-walk acceleration
// disturbance (the model error); attitude is taken from the measurement
// (motion capture attitude is precise).
// Onboard IMU as telemetry (imu_telemetry): the vehicle's gyro and
// accelerometer arrive delayed (telemetry_delay, shorter than the motion
// capture's in the seeds' setups). Over the span they cover, the replay
// integrates the measured body rate and specific force (a = R f - g)
// instead of the modelled response, so the prediction is right whatever
// the model gets wrong there; the model-error state is then learnt from the
// difference between measured and modelled acceleration at each sample
// (first-order, imu_bias_time_constant) instead of from the innovations,
// and carries the modelled span beyond the newest sample.
// Out-of-order measurements (a jittery link): the filter keeps its state
// after each of the last few fusions and the measurements since; a late
// measurement rewinds to the state before its time stamp and the newer ones
// are fused again after it, so arrival order does not change the result.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/common/enum_names.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/loop_messages.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/ring_buffer.hpp"
#include "kestrel/common/ring_deque.hpp"
#include "kestrel/common/rotor_drag_model.hpp"
#include "kestrel/predictor/vehicle_response_model.hpp"

namespace kestrel {

// Where alpha, beta, gamma come from (predictor.gains): written in the
// file (manual), or the steady-state Kalman filter of a noise model
// (kalman: measurement_sigma_m, disturbance_jerk_psd; tracker_gains.hpp).
enum class PredictorGains { kManual, kKalman };
inline constexpr EnumNames<PredictorGains, 2> kPredictorGainsNames{
    {{{PredictorGains::kManual, "manual"}, {PredictorGains::kKalman, "kalman"}}}};

struct PredictorParams {
  double dt{0.001};                 // integration step [s]
  double uplink_delay_s{0.005};     // command issue -> acting on the vehicle [s]
  double thrust_time_constant{0.03};
  double attitude_time_constant{0.06};
  double attitude_feedforward_lag{0.0};  // residual lag on a feed-forward turn (vehicle_response_model.hpp) [s]
  double alpha{0.6};                // position gain
  double beta{0.3};                 // velocity gain
  // Model-error gain (alpha-beta-gamma): a slowly varying acceleration the
  // replay model misses (mass or thrust-coefficient error, steady wind) is
  // learnt from the innovations and added to the prediction. 0: off.
  double gamma{0.0};
  PredictorGains gains{PredictorGains::kManual};
  double measurement_sigma_m{0.0005};   // kalman: the motion capture's position noise [m]
  double disturbance_jerk_psd{1000.0};  // kalman: white jerk of the disturbance [m^2/s^5]
  double max_horizon_s{0.5};        // longest forward integration allowed
  // How many fused measurements a late one can still be slotted in
  // between (out-of-order arrival); older than that it is dropped.
  int reorder_depth{16};
  bool imu_telemetry{false};             // feed the delayed onboard IMU into the replay
  double imu_bias_time_constant{0.01};   // [s] model-error learning from the IMU
  // false: no latency compensation, the filtered state at its measurement's
  // time stamp is handed on as it is (the baseline the benchmark compares).
  bool compensate{true};
  double mass{1.0};
  double gravity{9.81};
  double ground_height{0.0};
  // Derived (ControllerConfig::derive): the rotor drag the position law
  // compensates, none when it does not.
  RotorDragModel rotor_drag;
  void validate(ParamCheck& check) const;
  static FieldTable<PredictorParams> fields();  // names, limits, units (field_table.hpp)
  // The fields live tuning may change (Predictor::retune applies them).
  static FieldTable<PredictorParams> tunableFields();
  // gains: kalman: alpha, beta, gamma from the noise model at the motion
  // capture's interval (tracker_gains.hpp; validate the noise figures
  // first); manual: nothing. Not for the 1 kHz loop (an iteration).
  void deriveGains(double measurement_interval_s);
  // A tuning request's checks (live tuning): `before` the parameters flying,
  // *this the request. The limits (validate()), and with gains: kalman in
  // both, alpha, beta, gamma unchanged (derived, as a file may not write
  // them); then the gains derived for the interval.
  void checkTuning(const PredictorParams& before, double measurement_interval_s, ParamCheck& check);
  VehicleResponseParams response() const {
    return {dt, thrust_time_constant, attitude_time_constant, attitude_feedforward_lag, mass};
  }
};

struct IssuedCommand {
  double stamp{0.0};  // time the command left the position controller [s]
  double thrust{0.0};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};  // body-rate feed-forward [rad/s]
};

// One onboard IMU sample as it arrives over telemetry.
struct ImuSample {
  double stamp{0.0};  // time it was measured [s]
  Eigen::Vector3d gyro{Eigen::Vector3d::Zero()};            // body rate [rad/s]
  Eigen::Vector3d specific_force{Eigen::Vector3d::Zero()};  // accelerometer, body [m/s^2]
};

struct PredictedState {
  double stamp{0.0};    // time the state is predicted for [s]
  double horizon{0.0};  // stamp minus time of the newest fused measurement [s]
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
};

enum class PredictorStatus { kOk, kNoMeasurement, kHorizonExceeded };

class Predictor {
 public:
  explicit Predictor(const PredictorParams& p);

  void addCommand(const IssuedCommand& c);
  // The model-error acceleration learnt so far (gamma > 0) [m/s^2].
  const Eigen::Vector3d& accelerationBias() const { return fused_.acceleration_bias; }
  // In any order: a measurement older than the newest fused one is slotted
  // in at its time stamp (and counted); one older than the reorder depth,
  // or a repeat of a fused stamp, is dropped (and counted).
  void addMeasurement(const PoseMeasurement& m);
  // A telemetered IMU sample (used when imu_telemetry is on; in time order,
  // older or repeated stamps are ignored).
  void addImu(const ImuSample& s);
  // State at now + uplink delay.
  PredictorStatus predict(double now, PredictedState& out) const;

  int droppedMeasurements() const { return dropped_; }
  int reorderedMeasurements() const { return reordered_; }
  // Latency compensation on or off in flight (an A/B comparison through the
  // same link); the filter keeps running either way.
  void setCompensate(bool on) { p_.compensate = on; cache_valid_ = false; }
  // Live tuning, from the next update: the filter gains (alpha, beta, gamma
  // and where they came from), compensation on or off and the horizon
  // limit. The fused state, the model error learnt so far and the
  // histories are kept (the next prediction starts from the fused state).
  // The response model, depths and telemetry settings stay as built. No allocation.
  void retune(const PredictorParams& p);
  const PredictorParams& params() const { return p_; }
  bool compensating() const { return p_.compensate; }
  bool initialised() const { return initialised_; }

 private:
  struct ModelState {
    Eigen::Vector3d position{Eigen::Vector3d::Zero()};
    Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};
    ResponseState response;  // collective thrust and attitude of the response model
    Eigen::Vector3d acceleration_bias{Eigen::Vector3d::Zero()};  // what the model gets wrong [m/s^2]
    double stamp{0.0};
  };
  struct StampedCommand {
    double stamp{0.0};
    ResponseCommand command;
  };
  // A fusion as it happened: the state before it and the measurement, so a
  // late measurement can be slotted in before it.
  struct Fusion {
    ModelState before;
    PoseMeasurement measurement;
  };
  const StampedCommand* commandActingAt(double t) const;
  // learn: update the model-error state from the IMU samples on the way
  // (the fusion path; predictions only read it).
  void propagate(ModelState& s, double until, bool learn = false) const;
  void fuse(const PoseMeasurement& m);
  void pruneCommands();

  PredictorParams p_;
  VehicleResponseModel response_;
  // The queues span the history (reorder_depth fusions) and grow to it in
  // the first ticks of a flight.
  RingDeque<StampedCommand> commands_;
  RingBuffer<Fusion> history_;  // the last reorder_depth fusions, oldest first
  RingDeque<ImuSample> imu_;    // telemetered IMU samples from the oldest state a rewind may need
  std::vector<PoseMeasurement> refuse_;  // measurements being fused again after a late one
  ModelState fused_;
  // The last prediction, continued from on the next tick instead of from the
  // fused state: commands issued since act only after its time stamp (they
  // are issued at >= now and act uplink later), so the result is the same
  // state, step for step, at a fraction of the cost. A late command that
  // would act inside the cached span invalidates it (addCommand).
  mutable ModelState cached_;
  mutable bool cache_valid_{false};
  bool initialised_{false};
  int dropped_{0};
  int reordered_{0};
};

const char* toString(PredictorStatus s);

}  // namespace kestrel
