// The parameters of the modelled ground <-> vehicle links (the stages of
// this folder), besides motion capture, whose delay is the sensor's
// (sim/motion_capture.hpp).
#pragma once
#include <cstdint>

#include "kestrel/common/field_table.hpp"

namespace kestrel {

struct LinkDelays {
  double uplink_delay_s{0.005};     // position controller -> attitude controller [s]
  double uplink_jitter_s{0.0};      // extra uplink delay, uniform in [0, jitter] ticks (delay_line.hpp) [s]
  uint64_t uplink_jitter_seed{31};
  double telemetry_delay_s{0.010};  // onboard IMU -> predictor (predictor.imu_telemetry) [s]
  static FieldTable<LinkDelays> fields();  // limits; ChainConfig::validateLatency adds those of the tick
};

}  // namespace kestrel
