#!/usr/bin/env bash
# IMU telemetry in lockstep: mishra2017's wind benchmark with the onboard IMU
# fed to the predictor 10 ms late (config/scenarios/helix_wind_imu.yaml)
# through the five nodes over LCM and ROS must give the in-process batch
# runner's numbers tick for tick (batch_vs_lockstep.sh): the predictor node
# feeds the sample of tick j at tick j + delay, as the batch runner does.
set -euo pipefail
exec "$(dirname "${BASH_SOURCE[0]}")/batch_vs_lockstep.sh" \
  "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/config/scenarios/helix_wind_imu.yaml"
