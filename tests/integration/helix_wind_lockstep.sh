#!/usr/bin/env bash
# mishra2017's benchmark through the five nodes: the helix with the 5, 5, 5 m/s
# wind step (config/scenarios/helix_wind.yaml: drag, axial inflow,
# the disturbance observer on) flown in lockstep over LCM and ROS must give
# the in-process batch runner's numbers tick for tick (batch_vs_lockstep.sh);
# test_batch_runner's DisturbanceObserverHoldsTheHelixInTheSeedsWind asserts
# the tracking figures of that same run.
set -euo pipefail
exec "$(dirname "${BASH_SOURCE[0]}")/batch_vs_lockstep.sh" \
  "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/config/scenarios/helix_wind.yaml"
