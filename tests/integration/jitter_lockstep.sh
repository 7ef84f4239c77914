#!/usr/bin/env bash
# Link jitter in lockstep: the figure-eight through 50 ms of jittery latency
# (config/scenarios/figure_eight_jitter.yaml: motion-capture samples arrive
# out of order, overtaken commands are discarded) flown by the five nodes
# over LCM and ROS must give the in-process batch runner's numbers tick for
# tick (batch_vs_lockstep.sh): the jitter is drawn in sim time from seeded
# sources, so it is the same in both. test_batch_runner asserts the
# tracking figures of that run.
set -euo pipefail
exec "$(dirname "${BASH_SOURCE[0]}")/batch_vs_lockstep.sh" \
  "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/config/scenarios/figure_eight_jitter.yaml"
