// Latency-compensating predictor: delayed motion-capture poses and the
// history of issued commands in (and, with predictor.imu_telemetry, the
// onboard IMU through kestrel::TelemetryDelay), the state predicted to the
// moment the next command acts on the vehicle out (kestrel::PredictorLoop).
// The vehicle's telemetry brings, telemetry_delay_s late, the echo of the
// setpoint it flew at each tick (rotor_thrust_setpoint's echo fields), from
// which, with the motion-capture stamps, the latency is measured.
// Draws the estimate, the delayed measurement and the prediction horizon
// on ROS, publishes the measured latency; compensation can be switched off
// in flight (predictor/set_compensation).
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <cmath>
#include <optional>

#include "kestrel/common/so3.hpp"
#include "kestrel/links/link_ticks.hpp"
#include "kestrel/links/telemetry_delay.hpp"
#include "kestrel/predictor/predictor_loop.hpp"
#include "kestrel_nodes/PredictorConfig.h"
#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/live_tuning.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/loop_handoff.hpp"
#include "kestrel_nodes/node_main.hpp"
#include "kestrel_nodes/node_setup.hpp"
#include "kestrel_nodes/receive.hpp"
#include "kestrel_nodes/ros_convert.hpp"
#include "kestrel_nodes/tick_scheduler.hpp"
#include "kestrel_nodes/visualisation.hpp"

using namespace kestrel_nodes;

namespace {

// What the ROS thread draws of one tick, handed over by the loop.
struct RosSnapshot {
  double t{0.0};
  bool draw_estimate{false}, send_latency{false};
  kestrel::StateEstimate estimate;
  MocapMessage measurement, newest;
  double latency{0.0};  // NaN while there is no estimate
  double uplink{0.0}, measurement_delay{0.0};  // its two parts (NaN while unknown)
};

// The vehicle's telemetry that carries the echo of the setpoint it flies.
constexpr const char* kEchoLink = "rotor_thrust_setpoint";

class PredictorNode {
 public:
  PredictorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeSetup& s)
      : setup_(s),
        loop_(s.chain().predictor),
        telemetry_(s.chain().telemetry_delay_s, s.dt()),
        bus_(s.links(), s.vehicle(), s.injected_loss, s.simulator_on_this_host),
        out_(bus_.outlet("state_estimate")),
        codec_(s.chain().nominal.rotorCount()),
        ticks_(s.lockstep(), s.dt()),
        mocaps_(ticks_),
        // Tick k fuses mocap(k) after every command up to tick k-1 is known.
        commands_(ticks_, 1, [this](const TickMessage<kestrel::AttitudeSetpoint>& c) { loop_.addCommand(c.value); }),
        // The echo of tick j is taken at tick j + telemetry delay, as the
        // in-process chain's TelemetryDelay hands it on (a lost one is not
        // waited for: failure injection drops it as dropped).
        echoes_(ticks_, kestrel::linkTicks(s.chain().telemetry_delay_s, s.dt()),
                [this](const TickMessage<kestrel::UplinkEcho>& e) { loop_.addEcho(e.value); }),
        viz_every_(static_cast<int>(0.02 / s.dt())) {  // 50 Hz
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("estimate/odometry", kHandoffCapacity);
    meas_pub_ = nh.advertise<geometry_msgs::PoseStamped>("mocap/pose", kHandoffCapacity);
    // The measured total latency [s] (command issue -> the measurement of
    // its effect arriving: uplink delay from the vehicle's echo plus the
    // motion-capture delay), NaN while there is none.
    latency_pub_ = nh.advertise<std_msgs::Float64>("estimate/latency", 1);
    horizon_pub_ = nh.advertise<visualization_msgs::MarkerArray>("estimate/horizon_markers", 2);
    // Drained at the estimate's 50 Hz (the measurements come at 200 Hz of
    // sim time, four a drain in realtime).
    ros_timer_ = nh.createWallTimer(ros::WallDuration(handoffDrainPeriod(s.lockstep(), viz_every_ * s.dt())),
                                    [this](const ros::WallTimerEvent&) { publishRos(); });
    receive<kestrel_lcm::mocap_t>(bus_, "mocap", codec_, mocaps_);
    receive<kestrel_lcm::attitude_setpoint_t>(bus_, "attitude_setpoint", codec_, commands_);
    // The vehicle's telemetry: the whole message is checked at the door
    // (lcm_codec), its echo goes on.
    echoes_.setName(kEchoLink);
    receiveInto<kestrel_lcm::rotor_thrust_setpoint_t, kestrel::RotorThrustSetpoint>(
        bus_, kEchoLink, codec_,
        [this, link = std::string(kEchoLink)](int64_t tick, double t, const kestrel::RotorThrustSetpoint& m, int64_t origin_ns) {
          if (bus_.injectedLoss(link, t)) echoes_.drop(tick, t, origin_ns);  // (the name made once: no allocation per message)
          else echoes_.put(tick, t, m.echo, origin_ns);
        },
        [this] { return echoes_.wakesNode(); });
    // The onboard IMU as telemetry: the sample of tick j is fed at tick
    // j + telemetry delay, in sim time, as the in-process chain does.
    if (s.chain().predictor.imu_telemetry) {
      receiveInto<kestrel_lcm::imu_t, ImuMessage>(bus_, "imu", codec_,
                                                  [this](int64_t tick, double t, const ImuMessage& m, int64_t) {
                                                    telemetry_.send(tick, kestrel::ImuSample{t, m.reading.gyro, m.reading.specific_force});
                                                  });
      ticks_.waitFor([this](int64_t k) { return telemetry_.ready(k); });
    }
    ticks_.onResend([this] { out_.republish(); });
    countAllocations(ticks_, s);
    // Live tuning of the compensation and the filter gains
    // (dynamic_reconfigure on ~, live_tuning.hpp; predictor/set_compensation
    // goes the same way): checked on the ROS thread, applied at the next tick.
    const double interval = 1.0 / s.chain().mocap.rate_hz;
    live_ = std::make_unique<LiveTuning<kestrel_nodes::PredictorConfig, kestrel::PredictorParams>>(
        pnh, "predictor", "predictor", kestrel::PredictorParams::tunableFields(), s.chain().predictor,
        [interval](const kestrel::PredictorParams& before, kestrel::PredictorParams& p, kestrel::ParamCheck& c) {
          p.checkTuning(before, interval, c);
        },
        [this](const kestrel::PredictorParams& p) { return tuning_.push(p); });
    // (After the server: the service goes through it.)
    compensation_srv_ = nh.advertiseService("predictor/set_compensation", &PredictorNode::onSetCompensation, this);
  }

  void run() { runTicks(bus_, ticks_, [this](int64_t k, double t) { tick(k, t); }); }
  void report(TimingReport& r) const {
    ticks_.report(r);
    bus_.report(r);
    r.counters.emplace_back("ros_dropped", to_ros_.dropped());
  }

 private:
  void tick(int64_t k, double t) {
    // Live tuning: the newest accepted parameters, from this tick (the filter keeps its state).
    bool tuned = false;
    while (tuning_.pop(tuned_)) tuned = true;
    if (tuned) loop_.retune(tuned_);
    telemetry_.deliver(k, [this](const kestrel::ImuSample& s) { loop_.addImu(s); });
    const TickMessage<MocapMessage>* m = mocaps_.forTick(k);
    // Dropped by failure injection (lockstep): no sample this tick.
    const MocapMessage& meas = m && m->tick == k ? m->value : no_sample_;
    const kestrel::StateEstimate e = loop_.update(t, meas);
    if (meas && (!newest_ || meas->stamp > newest_->stamp)) newest_ = meas;
    if (loop_.lastStatus() != last_status_) {
      if (loop_.lastStatus() == kestrel::PredictorStatus::kHorizonExceeded)
        ROS_ERROR("predictor: %s (%.3f s > predictor.max_horizon_s)", kestrel::toString(loop_.lastStatus()), e.horizon);
      last_status_ = loop_.lastStatus();
    }
    codec_.encode(ticks_.current(), e, msg_);
    out_.publish(msg_);
    handToRos(k, t, e, meas);
  }

  // Loop thread: what the ROS side draws of this tick, when it draws anything.
  void handToRos(int64_t k, double t, const kestrel::StateEstimate& e, const MocapMessage& meas) {
    RosSnapshot& r = snapshot_;
    r.draw_estimate = k % viz_every_ == 0 && e.valid;
    r.send_latency = k % 100 == 0;
    r.measurement = meas;
    if (!r.draw_estimate && !r.send_latency && !meas) return;
    r.t = t;
    r.estimate = e;
    r.newest = newest_;
    r.latency = latency().value_or(std::nan(""));
    if (!loop_.latency().uplinkDelay(r.uplink)) r.uplink = std::nan("");
    if (!loop_.latency().measurementDelay(r.measurement_delay)) r.measurement_delay = std::nan("");
    to_ros_.push(r);
  }

  // ROS thread.
  void publishRos() {
    while (to_ros_.pop(drawn_)) {
      const RosSnapshot& r = drawn_;
      const kestrel::StateEstimate& e = r.estimate;
      if (r.draw_estimate) {
        const std::string frame = setup_.vehicle() + "/base_link_est";
        // The estimate carries no body rate: the rate of its attitude between
        // this snapshot and the previous one (attitudeError: body frame).
        Eigen::Vector3d rate = Eigen::Vector3d::Zero();
        if (last_odometry_t_ >= 0.0 && r.t > last_odometry_t_)
          rate = kestrel::attitudeError(last_odometry_attitude_, e.attitude) / (r.t - last_odometry_t_);
        last_odometry_t_ = r.t;
        last_odometry_attitude_ = e.attitude;
        odom_pub_.publish(toOdometry(r.t, frame, e.position, e.velocity, e.attitude, rate));
        tf_.sendTransform(toTransform(r.t, frame, e.position, e.attitude));
        if (r.newest && horizon_pub_.getNumSubscribers() > 0)
          horizon_pub_.publish(horizonMarkers(r.t, *r.newest, e,
                                              std::isnan(r.latency) ? std::nullopt
                                                                    : std::optional<MeasuredLatency>(MeasuredLatency{r.latency, r.uplink, r.measurement_delay})));
      }
      if (r.send_latency) {
        std_msgs::Float64 l;
        l.data = r.latency;
        latency_pub_.publish(l);
      }
      if (r.measurement && meas_pub_.getNumSubscribers() > 0)
        meas_pub_.publish(toPoseStamped(r.measurement->stamp, r.measurement->position, r.measurement->attitude));
    }
  }

  std::optional<double> latency() const {
    double l = 0.0;
    if (!loop_.latencyEstimate(l)) return std::nullopt;
    return l;
  }

  // Compensation on/off in flight (supervisory, ROS): the same change as
  // the reconfigure server's `compensate`, through it (checked, logged, and
  // the server's config follows); the loop applies it at its next tick.
  bool onSetCompensation(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    std::string message;
    res.success = live_->change([on = bool(req.data)](kestrel::PredictorParams& p) { p.compensate = on; }, message);
    res.message = std::string("latency compensation ") + (req.data ? "on" : "off") + ": " + message;
    return true;
  }

  const NodeSetup& setup_;
  kestrel::PredictorLoop loop_;
  kestrel::TelemetryDelay<kestrel::ImuSample> telemetry_;
  LcmBus bus_;
  LcmBus::Outlet& out_;
  LcmCodec codec_;
  kestrel_lcm::state_estimate_t msg_{};
  TickScheduler ticks_;
  Trigger<MocapMessage> mocaps_;
  const MocapMessage no_sample_{};
  Stream<kestrel::AttitudeSetpoint> commands_;
  Stream<kestrel::UplinkEcho> echoes_;
  MocapMessage newest_;  // the newest delayed measurement (by time stamp)
  kestrel::PredictorStatus last_status_{kestrel::PredictorStatus::kNoMeasurement};
  int viz_every_;
  LoopHandoff<RosSnapshot> to_ros_{kHandoffCapacity, RosSnapshot{}};
  RosSnapshot snapshot_, drawn_;
  double last_odometry_t_{-1.0};  // ROS thread: the previous estimate/odometry's time and attitude
  Eigen::Quaterniond last_odometry_attitude_{Eigen::Quaterniond::Identity()};
  ros::WallTimer ros_timer_;
  ros::Publisher odom_pub_, meas_pub_, latency_pub_, horizon_pub_;
  ros::ServiceServer compensation_srv_;
  tf2_ros::TransformBroadcaster tf_;
  LoopHandoff<kestrel::PredictorParams> tuning_{8, setup_.chain().predictor};
  kestrel::PredictorParams tuned_{setup_.chain().predictor};
  std::unique_ptr<LiveTuning<kestrel_nodes::PredictorConfig, kestrel::PredictorParams>> live_;
};

}  // namespace

int main(int argc, char** argv) { return nodeMain<PredictorNode>(argc, argv, "predictor"); }
