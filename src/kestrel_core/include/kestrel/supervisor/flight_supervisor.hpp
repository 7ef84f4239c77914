// Flight state machine of the position controller. It owns the reference
// the position loop tracks and the armed flag that reaches the ESCs, and
// refuses commands that make no sense in the current state.
//
//   LANDED --arm--> ARMED (on the ground, rotors at idle) --disarm--> LANDED
//   LANDED or ARMED --takeoff--> TAKING_OFF --(at height, settled)--> FLYING
//   FLYING --goto--> FLYING (new goal)      FLYING/TAKING_OFF --land--> LANDING
//   FLYING --trajectory--> FLYING (following it; at its end the goal is its
//   end point; goto, land or another trajectory take over at once)
//   FLYING/TAKING_OFF --land_now--> LANDING (fast descent, slowing near the ground)
//   LANDING --(on ground, still)--> LANDED  any --estop--> EMERGENCY (motors cut)
//   EMERGENCY --takeoff (once at rest on the ground)--> TAKING_OFF
//
// Envelope (flight_envelope.hpp): a trajectory is checked along its whole
// length before it is accepted; go-to, takeoff and trajectory targets stay
// at least min_flight_height above the ground. In flight the envelope
// monitor acts on its own (each action counted and described, envelopeEvents):
//   tilt past monitor_max_tilt for monitor_time  -> trajectory cancelled, hold here
//   outside the geofence                         -> trajectory cancelled, goal the nearest point inside
//   on the ground while flying                   -> land (then landed, disarmed)
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "kestrel/common/enum_names.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/fixed_text.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/loop_messages.hpp"
#include "kestrel/supervisor/flight_envelope.hpp"
#include "kestrel/trajectory/hermite_trajectory.hpp"
#include "kestrel/trajectory/trajectory.hpp"

namespace kestrel {

enum class FlightState { kLanded = 0, kTakingOff = 1, kFlying = 2, kLanding = 3, kEmergency = 4, kArmed = 5 };
const char* toString(FlightState s);

// The frame a velocity command (cmd_vel) is in: world (ENU), or body yaw
// (x forward, y left along the vehicle's heading, z up: the world frame
// turned by the reference's yaw, roll and pitch left out).
enum class VelocityFrame { kWorld = 0, kBody = 1 };
inline constexpr EnumNames<VelocityFrame, 2> kVelocityFrameNames{
    {{{VelocityFrame::kWorld, "world"}, {VelocityFrame::kBody, "body"}}}};

struct SupervisorParams {
  double takeoff_height{1.0};     // [m] above ground
  double climb_rate{0.6};         // takeoff reference speed [m/s]
  double climb_accel{1.0};        // acceleration and braking of the takeoff reference [m/s^2]
  double descent_rate{0.4};       // landing reference speed [m/s]
  double ground_height{0.0};
  double arrival_tolerance{0.05}; // [m] "at the goal"
  double yaw_arrival_tolerance{0.1};  // [rad] and at its yaw
  double landed_height{0.03};     // [m] above ground counts as touched down
  double landed_time{0.5};        // [s] still on the ground before disarming
  Eigen::Vector3d fence_min{-10.0, -10.0, 0.0};
  Eigen::Vector3d fence_max{10.0, 10.0, 5.0};
  double max_trajectory_start_offset{0.2};  // [m] from the current goal
  double min_flight_height{0.2};   // [m] above ground: lowest go-to, takeoff or trajectory point
  double max_speed{5.0};           // [m/s] a trajectory's reference speed
  double max_body_rate{6.0};       // [rad/s] a trajectory's feed-forward body rate
  double fast_descent_rate{1.0};   // land_now [m/s]
  double fast_descent_until{0.5};  // [m] above ground: land_now slows to descent_rate below it
  // In flight, tilt past this for monitor_time: hold here. Above what the
  // vehicle recovers from: the seed's 8.7 m/s wind step tilts it to 66 deg
  // (helix_wind, batch runner), the infeasible circle flew at 75-80.
  double monitor_max_tilt{1.3};    // [rad] (74 deg)
  double monitor_time{0.2};        // [s]
  // Velocity mode (velocity(), the cmd_vel topic): the frame of the
  // commands, how long after the last one the vehicle holds where it is,
  // and the acceleration of the reference towards a new velocity (and its
  // braking ahead of the geofence). Speed at most max_speed, yaw rate at
  // most max_body_rate.
  VelocityFrame cmd_vel_frame{VelocityFrame::kWorld};
  double cmd_vel_timeout{0.5};     // [s]
  double cmd_vel_accel{2.0};       // [m/s^2]
  // Go-to goals of the fly action: a rest-to-rest quintic from the current
  // goal, at most this fast (smoothGoTo); the action fails when the vehicle
  // is not at the goal fly_settle_timeout after the plan's end.
  double fly_speed{1.0};           // [m/s]
  double fly_accel{1.0};           // [m/s^2]
  double fly_settle_timeout{10.0}; // [s]
  // In a fleet (docs/swarm.md): a go-to, takeoff or trajectory whose target
  // (its end) comes closer than this to another vehicle's target is refused
  // (setOtherTargets). 0: no check.
  double min_target_separation{0.5};  // [m]
  void validate(ParamCheck& check) const;
  static FieldTable<SupervisorParams> fields();  // names, limits, units (field_table.hpp)
};

// A command's answer. The message is held in place (common/fixed_text.hpp):
// a mission step issues its command inside the position loop's tick, and an
// accepted command allocates nothing (a refusal builds its text on the heap).
using CommandMessage = FixedText<256>;
struct CommandResult {
  bool accepted{false};
  CommandMessage message;
};

// Where another vehicle of the fleet is going (its goal while it flies,
// where it is otherwise), as its status last said.
struct OtherVehicleTarget {
  std::string name;
  Eigen::Vector3d target{Eigen::Vector3d::Zero()};
};

class FlightSupervisor {
 public:
  // limits: the position law's and the vehicle's part of the envelope
  // (PositionLoop fills it; the defaults are PdPositionParams' defaults and
  // no thrust limit). The supervisor's own part comes from p.
  explicit FlightSupervisor(const SupervisorParams& p, const FlightEnvelope& limits = {});

  CommandResult takeoff(double height);  // height <= 0: the configured default
  // Take off to `height` above the ground (> 0, inside the fence and at
  // least min_flight_height) with the climb reference lasting `duration`:
  // the trapezoid at climb_accel whose cruise speed makes it that long
  // (duration 0: at climb_rate). Refused when the duration is shorter than
  // the climb at climb_accel allows (2 sqrt(distance / climb_accel)), needs
  // a speed past max_speed, or is longer than kMaxTakeoffDuration.
  CommandResult takeoffTo(double height, double duration);
  static constexpr double kMaxTakeoffDuration = 600.0;  // [s]
  CommandResult arm();     // landed and at rest only
  CommandResult disarm();  // armed on the ground only
  CommandResult land();
  // Land fast but safely: descend at fast_descent_rate down to
  // fast_descent_until above the ground, then at descent_rate (a trajectory
  // in progress ends). Emergency stop keeps its meaning: motors cut.
  CommandResult landNow();
  CommandResult goTo(const Eigen::Vector3d& target, double yaw);
  // A go-to at the current goal's height (rviz's 2D Nav Goal): flying only.
  CommandResult goToAtGoalHeight(double x, double y, double yaw);
  // What goTo checks of the target alone (finite, in the fence, not below
  // the minimum flight height): reads only what does not change after
  // construction, so it may be called without the commands' lock.
  CommandResult checkTarget(const Eigen::Vector3d& target, double yaw) const;
  // Velocity mode (flying only): fly `linear` (frame supervisor.cmd_vel_frame)
  // and turn at `yaw_rate` until the next command; cmd_vel_timeout after the
  // last one, hold where the vehicle is. The speed is scaled down to
  // max_speed (the yaw rate clipped to max_body_rate), the reference
  // accelerates at cmd_vel_accel and brakes so that it stops 0.1 m inside the
  // geofence and above the minimum flight height. A go-to, hold, trajectory
  // or land ends it at once.
  CommandResult velocity(const Eigen::Vector3d& linear, double yaw_rate);
  bool velocityMode() const { return velocity_mode_ || velocity_pending_; }
  CommandResult emergencyStop();
  // The other vehicles' targets (in a fleet; none by default): every target
  // this vehicle accepts afterwards keeps min_target_separation from each.
  // Assigning the same number of vehicles again allocates nothing.
  void setOtherTargets(const std::vector<OtherVehicleTarget>& others) { others_ = others; }
  const std::vector<OtherVehicleTarget>& otherTargets() const { return others_; }
  // A supervisor that starts while the vehicle flies (its node restarted,
  // roslaunch respawn) takes the flight over: landed (never commanded) and
  // above ground + min_flight_height, inside the fence -> flying, holding
  // at `position` with `yaw`. Refused otherwise, nothing changed.
  CommandResult resumeInFlight(const Eigen::Vector3d& position, double yaw);
  // Where a new plan starts: the current goal at rest, or while a trajectory
  // or the velocity mode moves the reference, the reference now (position,
  // velocity, acceleration, yaw).
  TimedPoint planStart() const;
  // Follow a trajectory from the next update on (flying only). Its start
  // must be within max_trajectory_start_offset of planStart() (the current
  // goal, or the reference in progress), and
  // every point (every 10 ms) inside the envelope (flight_envelope.hpp).
  CommandResult followTrajectory(std::shared_ptr<const Trajectory> trajectory);
  // The same with the envelope verdict taken beforehand by check() (which
  // reads only what does not change after construction, so a caller may
  // run it without the lock it holds around the supervisor's commands).
  CommandResult followTrajectory(std::shared_ptr<const Trajectory> trajectory, const EnvelopeCheck& verdict);
  EnvelopeCheck check(const Trajectory& trajectory) const { return checkTrajectory(trajectory, envelope_); }
  const FlightEnvelope& envelope() const { return envelope_; }
  // What the in-flight monitor did: how many times, and the last (text).
  int64_t envelopeEvents() const { return envelope_events_; }
  const CommandMessage& lastEnvelopeEvent() const { return last_event_; }
  // Stop where the vehicle is (flying only): the goal becomes the current
  // position and heading; a trajectory in progress ends.
  CommandResult hold();
  bool followingTrajectory() const { return trajectory_ != nullptr; }
  // The trajectory in progress (null: none) and the supervisor time it
  // started at (< 0: it starts at the next update).
  const Trajectory* trajectory() const { return trajectory_.get(); }
  double trajectoryStart() const { return pending_trajectory_ ? -1.0 : trajectory_start_; }
  // The trajectory in progress sampled at any time t (the supervisor's
  // clock): false when none is being followed. Tracking metrics compare the
  // vehicle with it at the vehicle's own time, whatever time the position
  // loop evaluates its reference for.
  bool trajectoryAt(double t, FlatReference& out) const;

  // Advances the state machine with the current estimate; returns the
  // reference for the position loop.
  const PositionReference& update(double t, const PositionEstimate& x, double dt);

  FlightState state() const { return state_; }
  bool armed() const {
    return state_ == FlightState::kArmed || state_ == FlightState::kTakingOff || state_ == FlightState::kFlying ||
           state_ == FlightState::kLanding;
  }
  // Armed but on the ground: the rotors idle, no thrust is commanded.
  bool idleOnGround() const { return state_ == FlightState::kArmed; }
  const Eigen::Vector3d& goal() const { return goal_; }
  double goalYaw() const { return goal_yaw_; }
  const PositionReference& reference() const { return ref_; }
  // True while the estimate is within arrival_tolerance of the goal and
  // yaw_arrival_tolerance of its yaw.
  bool atGoal() const { return at_goal_; }

 private:
  CommandResult refuse(const std::string& why) const { return {false, why}; }
  // Accepted (message empty) or the refusal of `what` (goto, takeoff,
  // trajectory) whose target comes too close to another vehicle's.
  CommandResult checkSeparation(const Eigen::Vector3d& target, const char* what) const;
  bool inFence(const Eigen::Vector3d& p) const;
  bool atRestOnGround() const;
  void monitorEnvelope(const PositionEstimate& x, double dt);
  void holdAt(const Eigen::Vector3d& p, double yaw);
  CommandResult startTakeoff(double height, double duration);
  void updateVelocity(double t, const PositionEstimate& x, double dt);
  void endVelocity() { velocity_mode_ = velocity_pending_ = false; }

  SupervisorParams p_;
  FlightEnvelope envelope_;
  int64_t envelope_events_{0};
  CommandMessage last_event_;
  double tilt_time_{0.0};  // [s] the estimate's tilt has been past monitor_max_tilt
  bool fast_descent_{false};
  bool outside_{false};  // the last estimate was outside the geofence
  FlightState state_{FlightState::kLanded};
  PositionReference ref_;
  std::shared_ptr<const Trajectory> trajectory_;
  double trajectory_start_{-1.0};  // [s]; < 0: starts at the next update
  bool pending_trajectory_{false};
  Eigen::Vector3d goal_{Eigen::Vector3d::Zero()};
  double goal_yaw_{0.0};
  bool pending_takeoff_{false};
  bool pending_land_{false};
  bool at_goal_{false};
  double still_time_{0.0};
  double climb_speed_{0.0};
  double climb_limit_{0.0};  // cruise speed of the takeoff in progress [m/s]
  // Velocity mode: the command (its frame) and the reference it integrates.
  bool velocity_mode_{false}, velocity_pending_{false};
  Eigen::Vector3d velocity_cmd_{Eigen::Vector3d::Zero()};
  double yaw_rate_cmd_{0.0};
  double velocity_last_t_{0.0};  // supervisor time of the last command
  Eigen::Vector3d velocity_p_{Eigen::Vector3d::Zero()}, velocity_v_{Eigen::Vector3d::Zero()};
  double velocity_yaw_{0.0};
  PositionEstimate last_;
  std::vector<OtherVehicleTarget> others_;
};

}  // namespace kestrel
