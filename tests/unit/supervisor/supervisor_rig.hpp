// The supervisor tests' rig: the shipped AR.Drone supervisor parameters and
// a fake vehicle whose estimate jumps to the last reference (never below the
// ground, where it stops), updated at dt = 1/64 s (exact times).
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "kestrel/supervisor/flight_supervisor.hpp"
#include "kestrel_config/config.hpp"

namespace supervisor_rig {

const std::string kConfigDir = KESTREL_CONFIG_DIR;
constexpr double kDt = 1.0 / 64.0;

inline kestrel::SupervisorParams shippedSupervisor() {
  return kestrel_config::loadChain(kConfigDir + "/vehicles/ardrone.yaml", kConfigDir + "/controllers/ardrone.yaml",
                                   kConfigDir + "/links.yaml")
      .supervisor;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

struct Rig {
  explicit Rig(const kestrel::SupervisorParams& p = shippedSupervisor()) : params(p), sup(p) {}
  kestrel::SupervisorParams params;
  kestrel::FlightSupervisor sup;
  kestrel::PositionEstimate x;
  double t{0.0};
  kestrel::PositionReference ref;  // the last update's

  void tick(bool follow = true) {
    t += kDt;
    ref = sup.update(t, x, kDt);
    if (follow) jumpTo(ref);
  }
  void jumpTo(const kestrel::PositionReference& r) {
    x.position = r.position;
    x.velocity = r.velocity;
    if (x.position.z() <= params.ground_height) {
      x.position.z() = params.ground_height;
      x.velocity.setZero();
    }
    x.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(r.yaw, Eigen::Vector3d::UnitZ()));
  }
  // Brings the supervisor into `s` through the documented transitions.
  void bringTo(kestrel::FlightState s) {
    using kestrel::FlightState;
    tick();
    if (s == FlightState::kLanded) return;
    if (s == FlightState::kArmed) {
      ASSERT_TRUE(sup.arm().accepted);
      tick();
      return;
    }
    if (s == FlightState::kEmergency) {
      ASSERT_TRUE(sup.emergencyStop().accepted);
      tick();
      return;
    }
    ASSERT_TRUE(sup.takeoff(0.0).accepted);
    tick();
    ASSERT_EQ(sup.state(), FlightState::kTakingOff);
    if (s == FlightState::kTakingOff) return;
    for (int i = 0; i < 2000 && sup.state() != FlightState::kFlying; ++i) tick();
    ASSERT_EQ(sup.state(), FlightState::kFlying) << "takeoff did not finish";
    if (s == FlightState::kFlying) return;
    ASSERT_TRUE(sup.land().accepted);
    tick();
    ASSERT_EQ(sup.state(), FlightState::kLanding);
  }
  void fly() { bringTo(kestrel::FlightState::kFlying); }
};

}  // namespace supervisor_rig
