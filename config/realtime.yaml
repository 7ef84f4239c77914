# How Linux schedules each node (launch arg realtime_file:=.../realtime.yaml,
# ROS param /kestrel/realtime_file; docs/realtime.md "Scheduling"). This is
# the shipped default: plain scheduling, as without a file. For SCHED_FIFO
# see realtime_fifo.yaml.
#
# `defaults` applies to every node; a node's block (simulator, esc,
# attitude_controller, predictor, position_controller, bridge) overrides it
# key by key. Every key is optional:
#   scheduler       other | fifo (SCHED_FIFO, needs root or CAP_SYS_NICE)
#   priority        1..99, the SCHED_FIFO priority (unused with other)
#   lock_memory     mlockall(MCL_CURRENT | MCL_FUTURE): no page faults in
#                   the loop (needs CAP_IPC_LOCK or a large RLIMIT_MEMLOCK)
#   cpus            CPU indices the loop thread (which reads the node's LCM
#                   sockets) may run on; [] = no pinning
#   timer_slack_ns  0..1e9, prctl(PR_SET_TIMERSLACK) of the loop thread;
#                   0 means the minimum, 1 ns (prctl's own 0 would reset it
#                   to the default, 50000). The kernel gives SCHED_FIFO
#                   threads no slack, so it matters with other (or when fifo
#                   is refused).
# What the kernel refuses is a warning naming the setting; the node goes on
# with what it got (logged as "scheduling ..." at start).
defaults:
  scheduler: other
  priority: 50
  lock_memory: false
  cpus: []
  timer_slack_ns: 50000
simulator: {}
esc: {}
attitude_controller: {}
predictor: {}
position_controller: {}
