#!/usr/bin/env bash
# kestrel_batch's progress line (kestrel_runner/progress_line.hpp): piped, the
# run prints exactly its results on stdout and nothing on stderr (no
# carriage return, no escape sequence); on a terminal (a pseudo-terminal from
# `script`, util-linux) the progress line appears on stderr, and stdout sent
# to a file still holds exactly the results.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
batch="$ROOT/devel/lib/kestrel_runner/kestrel_batch"
args=(--scenario "$ROOT/config/scenarios/hover_calm.yaml" --duration 3)
# The results with the wall time and the speed (the run's only varying figures) masked.
mask() { sed -E 's/simulated in [0-9.]+ s \([0-9]+x real time\)/simulated in WALL s (SPEEDx real time)/'; }
# What the results look like (the figures themselves are the physics', and
# the same on a terminal: compared below).
shape='^scenario hover_calm: 3\.000 s simulated in WALL s \(SPEEDx real time\), mission still running when the duration ended
position RMSE [0-9.]+ m, max error [0-9.]+ m, attitude RMSE [0-9.]+ deg, saturated ticks [0-9]+$'
fail=0

"$batch" "${args[@]}" >"$work/out" 2>"$work/err" | cat
if [ -s "$work/err" ]; then
  echo "piped: stderr holds $(wc -c <"$work/err") bytes (expected none):"; cat -A "$work/err" | head -5; fail=1
fi
expected=$(mask <"$work/out")
if ! [[ "$expected" =~ $shape ]] || [ "$(wc -l <"$work/out")" != 2 ]; then
  echo "piped: stdout was"; cat -A "$work/out"; echo "expected two lines like"; echo "$shape"; fail=1
fi
if LC_ALL=C grep -q $'[\r\033]' "$work/out"; then echo "piped: stdout holds a carriage return or an escape"; fail=1; fi

# On a terminal: stderr is the pseudo-terminal, stdout a file.
script -qfec "$(printf '%q ' "$batch" "${args[@]}") >$(printf '%q' "$work/tty_out")" "$work/typescript" >/dev/null
if ! LC_ALL=C grep -q $'\r\033\\[Khover_calm: [0-9.]* / 3.0 s sim, [0-9.]* s wall, [0-9]*x real time' "$work/typescript"; then
  echo "terminal: no progress line on stderr (expected 'hover_calm: D / 3.0 s sim, W s wall, Nx real time'); it showed:"
  cat -A "$work/typescript" | head -5; fail=1
fi
if [ "$(mask <"$work/tty_out")" != "$expected" ]; then
  echo "terminal: stdout (a file) was"; cat -A "$work/tty_out"; echo "expected what the piped run printed:"; echo "$expected"; fail=1
fi
[ "$fail" = 0 ] && echo "batch progress: piped output unchanged, progress line on a terminal"
exit "$fail"
