// The stages of one in-process chain tick (in_process_chain.hpp), and an
// observer told as each begins and ends: the no-allocation test counts each
// stage's allocations separately, so a failure names the stage. step() runs
// them in this order, except that the predictor is entered twice: to
// predict, and after the position loop to take the command it issued.
#pragma once
#include <cstddef>

#include "kestrel/common/enum_names.hpp"

namespace kestrel {

enum class ChainStage {
  kSensors,       // the world's sensors sample the tick (IMU, motion capture and its delay, rotor feedback)
  kTelemetry,     // the vehicle's telemetry down to the predictor: the echo of the setpoint flown, the IMU (predictor.imu_telemetry)
  kPredictor,     // fuse and predict; take the issued command
  kPosition,      // position loop: supervisor, mission, position law
  kUplink,        // the setpoint through the uplink delay
  kAttitude,      // attitude loop: estimator, law, mixer
  kEsc,           // ESC bank
  kWorldStep,     // wind, motors, aerodynamics, rigid body to the next tick
};
inline constexpr size_t kChainStageCount = 8;
inline constexpr EnumNames<ChainStage, kChainStageCount> kChainStageNames{{{{ChainStage::kSensors, "sensors"},
                                                            {ChainStage::kTelemetry, "telemetry"},
                                                            {ChainStage::kPredictor, "predictor"},
                                                            {ChainStage::kPosition, "position"},
                                                            {ChainStage::kUplink, "uplink"},
                                                            {ChainStage::kAttitude, "attitude"},
                                                            {ChainStage::kEsc, "esc"},
                                                            {ChainStage::kWorldStep, "world_step"}}}};
inline const char* toString(ChainStage s) { return kChainStageNames.toString(s); }

class ChainStageObserver {
 public:
  virtual void begin(ChainStage stage) = 0;
  virtual void end(ChainStage stage) = 0;

 protected:
  ~ChainStageObserver() = default;
};

}  // namespace kestrel
