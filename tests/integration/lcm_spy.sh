#!/usr/bin/env bash
# scripts/lcm-spy and the Java types it shows (built by catkin_make, nothing
# built here):
#  1. devel/share/java/kestrel_lcm.jar holds the seven message classes;
#  2. those classes decode real traffic: 4 s of the lockstep demo flight
#     logged by LCM's own lcm-logger on the imu link, read back with LCM's Java
#     log reader and kestrel_lcm.imu_t (LcmLogImu.java), every message equal to
#     the simulator's CSV log of the same ticks (truth attitude: C++ encoder ->
#     Java decoder, exact to the 12 decimals printed);
#  3. --list gives the nodes' ports (slot 2: every port moved by twice the
#     links file's span), a bad slot or link is refused with exit 2 and a reason;
#  4. scripts/lcm-spy (every link) starts one spy window per link under Xvfb,
#     is still running 5 s later with no exception on stderr, and SIGTERM ends
#     it and every spy it started.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
spy="" xvfb=""
cleanup() {
  [ -n "$spy" ] && kill -TERM "$spy" 2>/dev/null || true
  [ -n "$xvfb" ] && kill -TERM "$xvfb" 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
jar="$ROOT/devel/share/java/kestrel_lcm.jar"
types=(imu_t mocap_t rotor_feedback_t state_estimate_t attitude_setpoint_t rotor_thrust_setpoint_t motor_command_t)

# --- 1. the jar -------------------------------------------------------------------
[ -f "$jar" ] || fail "$jar missing (expected catkin_make to build it: JDK and liblcm-java installed?)"
jar tf "$jar" >"$work/jar.txt"
for t in "${types[@]}"; do
  grep -qx "kestrel_lcm/$t.class" "$work/jar.txt" || fail "kestrel_lcm/$t.class not in $jar; it holds: $(tr '\n' ' ' <"$work/jar.txt")"
done
echo "jar: the ${#types[@]} classes are in $jar"

# --- 2. decode real traffic ----------------------------------------------------------
imu_url=$("$ROOT/devel/lib/kestrel_config/kestrel_link_urls" --links "$ROOT/config/links.yaml" --link imu | awk '{print $3}')
sed -e "s#vehicles/#$ROOT/config/vehicles/#; s#controllers/#$ROOT/config/controllers/#; s#links: links.yaml#links: $ROOT/config/links.yaml#" \
    -e 's#duration_s: 0 .*#duration_s: 4#' "$ROOT/config/scenarios/demo.yaml" >"$work/demo4.yaml"
grep -q 'duration_s: 4' "$work/demo4.yaml" || fail "could not make a 4 s copy of demo.yaml"
lcm-logger --lcm-url="$imu_url" -c 'ardrone/imu' "$work/imu.lcmlog" >"$work/logger.log" 2>&1 &
logger=$!
sleep 1
rc=0
lockstep_launch "$work/demo4.yaml" "$work/result.txt" "$work/sim.csv" "$work/launch.log" 120 || rc=$?
sleep 0.5
kill -INT "$logger"; wait "$logger" || true
[ "$rc" = 0 ] || { tail -20 "$work/launch.log"; fail "the 4 s lockstep flight ended with status $rc (expected 0)"; }
CLASSPATH="/usr/share/java/lcm.jar:$jar" java "$ROOT/tests/integration/LcmLogImu.java" "$work/imu.lcmlog" ardrone/imu \
  >"$work/java.txt" 2>"$work/java.err" || { cat "$work/java.err"; fail "the Java decoder failed"; }
cat "$work/java.err"
/usr/bin/python3 - "$work/java.txt" "$work/sim.csv" <<'PY'
import csv, sys
java = [l.split() for l in open(sys.argv[1])]
rows = {int(r['tick']): r for r in csv.DictReader(open(sys.argv[2]))}
if len(java) < 3000:
    sys.exit('FAIL: %d imu_t messages decoded (expected at least 3000 of the 4000 ticks of 4 s)' % len(java))
moved = 0
for tick, t, qw, qx, qy, qz, fz in java:
    k = int(tick)
    if abs(float(t) - k * 0.001) > 1e-9:
        sys.exit('FAIL: tick %d decoded with t = %s (expected %.3f)' % (k, t, k * 0.001))
    r = rows.get(k)
    if r is None:
        continue
    want = [float(r[c]) for c in ('qw', 'qx', 'qy', 'qz')]
    got = [float(v) for v in (qw, qx, qy, qz)]
    if max(abs(a - b) for a, b in zip(want, got)) > 1e-11:
        sys.exit('FAIL: tick %d: Java decoded truth attitude %s, the simulator logged %s' % (k, got, want))
    moved += abs(want[0] - 1.0) > 1e-9
if moved < 100:
    sys.exit('FAIL: only %d decoded attitudes differ from level (expected a flight, not a vehicle at rest)' % moved)
print('decode: %d imu_t messages decoded in Java, each equal to the simulator CSV (%d not level)' % (len(java), moved))
PY

# --- 3. the URLs ------------------------------------------------------------------------
"$ROOT/scripts/lcm-spy" --list >"$work/list0.txt"
"$ROOT/scripts/lcm-spy" --list --slot 2 >"$work/list2.txt"
[ "$(wc -l <"$work/list0.txt")" = 7 ] || fail "--list printed $(wc -l <"$work/list0.txt") links (expected 7): $(cat "$work/list0.txt")"
grep -q '^imu imu udpm://239.255.76.67:7611?ttl=0' "$work/list0.txt" || fail "slot 0: imu not on port 7611: $(cat "$work/list0.txt")"
grep -q '^motor_command motor_command udpm://239.255.76.67:7631?ttl=0' "$work/list2.txt" ||
  fail "slot 2: motor_command not on 7617 + 2 x 7 = 7631: $(cat "$work/list2.txt")"
if "$ROOT/scripts/lcm-spy" --list --slot 1000 2>"$work/bad.err"; then fail "--slot 1000 accepted (expected exit 2)"; fi
grep -q 'slot.*\[0, 999\]' "$work/bad.err" || fail "--slot 1000: message does not name the limit: $(cat "$work/bad.err")"
if "$ROOT/scripts/lcm-spy" --list --link nosuch 2>"$work/bad.err"; then fail "--link nosuch accepted (expected exit 2)"; fi
grep -q "nosuch.*no such link" "$work/bad.err" || fail "--link nosuch: $(cat "$work/bad.err")"
echo "urls: slot 0 and 2 as the nodes move them; bad --slot and --link refused"

# --- 4. the spy windows -------------------------------------------------------------------
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$work/display" >"$work/xvfb.log" 2>&1 &
xvfb=$!
for ((i = 0; i < 100; i++)); do [ -s "$work/display" ] && break; sleep 0.1; done
[ -s "$work/display" ] || fail "Xvfb did not start: $(cat "$work/xvfb.log")"
export DISPLAY=":$(head -n1 "$work/display")"
"$ROOT/scripts/lcm-spy" >"$work/spy.out" 2>"$work/spy.err" &
spy=$!
windows=0
for ((i = 0; i < 600; i++)); do
  windows=$(xwininfo -root -children 2>/dev/null | grep -c '"LCM Spy"' || true)
  [ "$windows" -ge 7 ] && break
  kill -0 "$spy" 2>/dev/null || break
  sleep 0.1
done
[ "$windows" = 7 ] || { cat "$work/spy.err"; fail "$windows LCM Spy windows (expected 7, one per link)"; }
sleep 5
kill -0 "$spy" 2>/dev/null || { cat "$work/spy.err"; fail "scripts/lcm-spy exited within 5 s of its windows"; }
if grep -E 'Exception|Error|Unrecognized' "$work/spy.err"; then fail "the lines above are on the spies' stderr (expected none)"; fi
grep -q 'Found 7 LCM types' "$work/spy.out" || { cat "$work/spy.out"; fail "a spy did not find the 7 Kestrel types on its CLASSPATH"; }
javas=$(pgrep -P "$spy" -c java || true)
kill -TERM "$spy"
rc=0; wait "$spy" || rc=$?
spy=""
sleep 1
left=$(xwininfo -root -children 2>/dev/null | grep -c '"LCM Spy"' || true)
[ "$left" = 0 ] || fail "$left spy windows left after SIGTERM to scripts/lcm-spy (expected 0)"
echo "spy: 7 windows ($javas java processes), running after 5 s, stderr clean, all gone on SIGTERM (exit $rc)"
