// A scripted flight: supervisor commands issued one after another, each
// step advancing on the vehicle's own progress (reached, landed, waited), so
// that a lockstep run always issues the same command at the same tick.
#pragma once
#include <memory>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kestrel/common/enum_names.hpp"
#include "kestrel/supervisor/flight_supervisor.hpp"
#include "kestrel/trajectory/trajectory.hpp"

namespace kestrel {

struct MissionStep {
  enum class Action { kTakeoff, kGoTo, kHold, kLand, kTrajectory };
  Action action{Action::kHold};
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  // goto target
  double yaw{0.0};                                    // goto heading [rad]
  double height{0.0};                                 // takeoff height, <= 0: default
  double hold_s{1.0};                                 // time to stay at the goal / hold duration
  bool wait_for_arrival{true};                        // goto/takeoff: false = move on after hold_s
  double timeout_s{30.0};                             // step fails after this long
  std::shared_ptr<const Trajectory> trajectory;       // kTrajectory: followed to its end, then hold_s
};

inline constexpr EnumNames<MissionStep::Action, 5> kMissionActionNames{
    {{{MissionStep::Action::kTakeoff, "takeoff"}, {MissionStep::Action::kGoTo, "goto"}, {MissionStep::Action::kHold, "hold"},
      {MissionStep::Action::kLand, "land"}, {MissionStep::Action::kTrajectory, "trajectory"}}}};

struct MissionParams {
  double start_delay_s{0.5};
  std::vector<MissionStep> steps;
  void validate(ParamCheck& check) const;
};

enum class MissionStatus { kIdle, kRunning, kCompleted, kFailed };
const char* toString(MissionStatus s);

class MissionSequencer {
 public:
  explicit MissionSequencer(const MissionParams& p);

  // Call once per position-loop cycle, before supervisor.update().
  MissionStatus update(double t, FlightSupervisor& supervisor);

  MissionStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  size_t currentStep() const { return index_; }

 private:
  // The message is formatted in place, into room reserved at construction,
  // so that ending the mission allocates nothing either.
  static constexpr size_t kMessageCapacity = 320;  // "step N: " and a command's message
  template <typename... Args>
  void setMessage(const char* fmt, Args... args);

  MissionParams p_;
  MissionStatus status_{MissionStatus::kIdle};
  std::string message_;
  size_t index_{0};
  bool issued_{false};
  double step_start_{0.0};
  double condition_since_{-1.0};
};

}  // namespace kestrel
