# SCHED_FIFO for the flight stack on a 2-core machine (launch arg
# realtime_file:=.../realtime_fifo.yaml; docs/realtime.md "Scheduling").
# Keys as in realtime.yaml. The 1 kHz loop (simulator -> attitude
# controller -> ESC -> simulator) at 60 runs ahead of the outer loop
# (predictor, position controller) at 50; both stay below the kernel's
# per-CPU threads at 99. The loop thread reads its LCM sockets itself (no
# receive threads); roscpp's threads and the ROS callback thread stay
# SCHED_OTHER.
# Memory locked; the minimum timer slack (it only matters if the kernel
# refuses FIFO). Pinned: the onboard loop's three processes share CPU 0
# (they run one after the other each tick, so no wake-up crosses cores),
# the outer loop has CPU 1. What it gives against plain scheduling, from
# the same bench run: docs/benchmarks.md "realtime".
defaults:
  scheduler: fifo
  priority: 50
  lock_memory: true
  cpus: [1]
  timer_slack_ns: 0
simulator: {priority: 60, cpus: [0]}
esc: {priority: 60, cpus: [0]}
attitude_controller: {priority: 60, cpus: [0]}
predictor: {priority: 50}
position_controller: {priority: 50}
# The ROS bridge (bridge:=true) is no loop: it must never preempt one.
bridge: {scheduler: other, lock_memory: false, cpus: []}
