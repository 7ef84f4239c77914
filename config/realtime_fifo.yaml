# SCHED_FIFO for the flight stack on a 2-core machine (launch arg
# realtime_file:=.../realtime_fifo.yaml; docs/realtime.md "Scheduling").
# Keys as in realtime.yaml. The 1 kHz loop (simulator -> attitude
# controller -> ESC -> simulator) at 60 runs ahead of the outer loop
# (predictor, position controller) at 50; both stay below the kernel's
# per-CPU threads at 99. The LCM receive threads inherit their node's
# priority; roscpp's threads and the ROS callback thread stay SCHED_OTHER.
# Memory locked; the minimum timer slack (it only matters if the kernel
# refuses FIFO). No pinning: five processes share two cores, and no
# pinning was measured better.
defaults:
  scheduler: fifo
  priority: 50
  lock_memory: true
  cpus: []
  timer_slack_ns: 0
simulator: {priority: 60}
esc: {priority: 60}
attitude_controller: {priority: 60}
predictor: {priority: 50}
position_controller: {priority: 50}
