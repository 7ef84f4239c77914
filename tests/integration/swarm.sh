#!/usr/bin/env bash
# Fleets in lockstep (docs/swarm.md): config/swarms/two.yaml and then
# four.yaml, each launched from its one fleet file by kestrel_swarm (the
# launch launch/swarm.launch runs) with the rostest node swarm_test.py added:
# one /clock, hover and crossing go-tos within the single vehicle's bounds,
# a go-to too close to another vehicle's target refused, one time across the
# simulators, and no LCM message of one vehicle on another's sockets. Fails
# when the fleet file is refused, when rostest fails or when its results
# file does not show every test case run.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
# rostest takes a file inside a package (it names the results after it):
# the generated files go to a hidden folder of kestrel_tests, removed at exit.
work=$(mktemp -d -p "$ROOT/src/kestrel_tests" .swarm.XXXXXX)
trap 'rm -rf "$work"' EXIT
status=0
for fleet in two four; do
    file="$ROOT/config/swarms/$fleet.yaml"
    /usr/bin/python3 "$ROOT/src/kestrel_py/scripts/kestrel_swarm" "$file" \
        --test "swarm_$fleet:kestrel_py:swarm_test.py:900:$file $work/$fleet.json" --out "$work/$fleet.test"
    echo "== $fleet: rostest $work/$fleet.test"
    if ! rostest --results-base-dir "$work/results" "$work/$fleet.test" > "$work/$fleet.log" 2>&1; then
        echo "rostest of fleet $fleet failed; its output:"; tail -n 80 "$work/$fleet.log"; status=1; continue
    fi
    xml="$work/results/kestrel_tests/rosunit-swarm_$fleet.xml"
    cases=$(grep -o '<testcase ' "$xml" 2>/dev/null | wc -l || true)
    if [ "${cases:-0}" -ne 7 ] || grep -q '<failure\|<error' "$xml"; then
        echo "fleet $fleet: expected 7 test cases passed, the results file ($xml) shows ${cases:-0}:"
        cat "$xml" 2>/dev/null; status=1; continue
    fi
    echo "fleet $fleet, measured:"; cat "$work/$fleet.json"; echo
    echo "fleet $fleet: 7 test cases passed"
done
exit $status
