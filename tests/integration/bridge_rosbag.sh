#!/usr/bin/env bash
# `rosbag record -a` holds every bridged topic: the lockstep demo mission
# with the bridge on (bridge:=true, decimation 10), recorded for 5 s of ROS
# time (sim time: use_sim_time), read back with the rosbag Python API.
# Expected: imu, rotor_speeds/measured, motor_commands and wrench_setpoint
# each in the bag with the types of docs/bridge.md, their stamps one
# decimation (10 ticks, 10 ms) apart without a gap, over at least 2 s: the
# recording's clock starts before `-a` has found and subscribed to the
# topics (it asks the master once a second; measured here: 3.3 s of the 5).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
launch=
cleanup() {
  if [ -n "$launch" ] && kill -0 "$launch" 2>/dev/null; then kill -INT "$launch"; wait "$launch" || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
roslaunch "$ROOT/launch/chain.launch" mode:=lockstep bridge:=true scenario:="$ROOT/config/scenarios/demo.yaml" \
    >"$work/launch.log" 2>&1 </dev/null &
launch=$!
# Up once the bridge publishes (the mission flies by itself).
for ((i = 0; i < 600; ++i)); do
  timeout 5 rostopic echo -n1 /ardrone/imu/header/stamp/secs >/dev/null 2>&1 && break
  kill -0 "$launch" 2>/dev/null || { echo "the launch ended before the bridge published:"; tail -30 "$work/launch.log"; exit 1; }
  sleep 0.1
done
timeout 120 rosbag record -a --duration=5 -O "$work/bridged.bag" >"$work/record.log" 2>&1 || {
  echo "rosbag record failed:"; cat "$work/record.log"; exit 1; }
/usr/bin/python3 - "$work/bridged.bag" <<'PY'
import sys
import rosbag

want = {'/ardrone/imu': 'sensor_msgs/Imu', '/ardrone/rotor_speeds/measured': 'sensor_msgs/JointState',
        '/ardrone/motor_commands': 'sensor_msgs/JointState', '/ardrone/wrench_setpoint': 'geometry_msgs/WrenchStamped'}
decimation, dt = 10, 0.001
fail = False
with rosbag.Bag(sys.argv[1]) as bag:
    topics = bag.get_type_and_topic_info().topics
    for topic, kind in sorted(want.items()):
        if topic not in topics:
            print('%s: not in the bag (it holds %s)' % (topic, ', '.join(sorted(topics))))
            fail = True
            continue
        if topics[topic].msg_type != kind:
            print('%s: type %s, expected %s' % (topic, topics[topic].msg_type, kind))
            fail = True
        ticks = [round(m.header.stamp.to_sec() / dt) for _, m, _ in bag.read_messages(topics=[topic])]
        gaps = [(a, b) for a, b in zip(ticks, ticks[1:]) if b - a != decimation]
        span = (ticks[-1] - ticks[0]) * dt
        print('%s: %d messages over %.2f s of sim time, %d gaps' % (topic, len(ticks), span, len(gaps)))
        if gaps:
            print('  ticks not %d apart: %s' % (decimation, gaps[:5]))
            fail = True
        if span < 2.0:
            print('  expected at least 2 s of a 5 s recording')
            fail = True
sys.exit(1 if fail else 0)
PY
echo "rosbag record -a: every bridged topic, every decimated tick"
