#include "kestrel/supervisor/mission.hpp"

#include <cstdio>

namespace kestrel {

const char* toString(MissionStatus s) {
  switch (s) {
    case MissionStatus::kIdle: return "idle";
    case MissionStatus::kRunning: return "running";
    case MissionStatus::kCompleted: return "completed";
    case MissionStatus::kFailed: return "failed";
  }
  return "?";
}

void MissionParams::validate(ParamCheck& check) const {
  check.nonNegative("mission.start_delay_s", start_delay_s);
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string f = "mission.steps[" + std::to_string(i) + "]";
    check.finite(f + ".position", steps[i].position);
    check.finite(f + ".yaw", steps[i].yaw);
    check.finite(f + ".height", steps[i].height);
    check.nonNegative(f + ".hold_s", steps[i].hold_s);
    check.positive(f + ".timeout_s", steps[i].timeout_s);
  }
}

MissionSequencer::MissionSequencer(const MissionParams& p) : p_(p) { message_.reserve(kMessageCapacity); }

template <typename... Args>
void MissionSequencer::setMessage(const char* fmt, Args... args) {
  char text[kMessageCapacity];
  std::snprintf(text, sizeof text, fmt, args...);
  message_.assign(text);  // within the capacity reserved: no allocation
}

MissionStatus MissionSequencer::update(double t, FlightSupervisor& sup) {
  if (status_ == MissionStatus::kCompleted || status_ == MissionStatus::kFailed) return status_;
  if (status_ == MissionStatus::kIdle) {
    if (t < p_.start_delay_s) return status_;
    status_ = MissionStatus::kRunning;
  }
  if (index_ >= p_.steps.size()) {
    status_ = MissionStatus::kCompleted;
    setMessage("completed");
    return status_;
  }
  const MissionStep& s = p_.steps[index_];
  if (!issued_) {
    CommandResult r{true, "hold"};
    switch (s.action) {
      case MissionStep::Action::kTakeoff: r = sup.takeoff(s.height); break;
      case MissionStep::Action::kGoTo: r = sup.goTo(s.position, s.yaw); break;
      case MissionStep::Action::kLand: r = sup.land(); break;
      case MissionStep::Action::kHold: break;
      case MissionStep::Action::kTrajectory: r = sup.followTrajectory(s.trajectory); break;
    }
    if (!r.accepted) {
      status_ = MissionStatus::kFailed;
      setMessage("step %zu: %s", index_, r.message.c_str());
      return status_;
    }
    issued_ = true;
    step_start_ = t;
    condition_since_ = -1.0;
    return status_;
  }
  bool condition = false;
  double needed = 0.0;
  switch (s.action) {
    case MissionStep::Action::kTakeoff:
      condition = sup.state() == FlightState::kFlying && (sup.atGoal() || !s.wait_for_arrival);
      needed = s.hold_s;
      break;
    case MissionStep::Action::kGoTo:
      condition = sup.atGoal() || !s.wait_for_arrival;
      needed = s.hold_s;
      break;
    case MissionStep::Action::kLand:
      condition = sup.state() == FlightState::kLanded;
      break;
    case MissionStep::Action::kHold:
      condition = true;
      needed = s.hold_s;
      break;
    case MissionStep::Action::kTrajectory:
      condition = sup.state() == FlightState::kFlying && !sup.followingTrajectory();
      needed = s.hold_s;
      break;
  }
  if (sup.state() == FlightState::kEmergency) {
    status_ = MissionStatus::kFailed;
    setMessage("step %zu: emergency stop", index_);
    return status_;
  }
  if (condition) {
    if (condition_since_ < 0.0) condition_since_ = t;
    if (t - condition_since_ >= needed - 1e-9) {
      ++index_;
      issued_ = false;
    }
  } else {
    condition_since_ = -1.0;
    if (t - step_start_ > s.timeout_s) {
      status_ = MissionStatus::kFailed;
      setMessage("step %zu: timed out after %g s", index_, s.timeout_s);
    }
  }
  return status_;
}

}  // namespace kestrel
