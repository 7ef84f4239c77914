#!/usr/bin/env bash
# scripts/demo --video, headless (its own Xvfb, 1920x1080): the realtime demo
# mission completes; flight.mp4 is H.264 and flight.gif a GIF, each with
# frames and a duration within 1 s of the recording's wall time (ffprobe,
# checked again here from the files, not only from the demo's own verdict);
# the GIF is 480 px wide and under 3 MB; and the follow camera shows the
# vehicle large: in the screenshots taken in flight, the rotor discs and
# thrust arrows (coloured by thrust: the pink-violet of the colour map near
# hover, hue 290-358 degrees, saturation > 0.35; nothing else in the scene has
# that hue) cover more than MIN_ROTOR_PIXELS pixels in at least one of them.
# Measured on this machine (rviz/demo.rviz, 1920x1080): about 30000 pixels
# with the follow camera at 1.6 m, 3 with the fixed camera before it.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/env.sh"
MIN_ROTOR_PIXELS=10000
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
unset DISPLAY
rc=0
"$ROOT/scripts/demo" --video --out "$out" --timeout 240 >"$out/demo.log" 2>&1 || rc=$?
[ "$rc" = 0 ] || { tail -25 "$out/demo.log"; cat "$out/video.txt" 2>/dev/null || true; fail "scripts/demo --video exited $rc (expected 0)"; }
cat "$out/video.txt"
wall=$(sed -n 's/^recorded: \([0-9.]*\) s of wall time$/\1/p' "$out/video.txt")
[ -n "$wall" ] || fail "video.txt does not say how long the recording ran: $(cat "$out/video.txt")"

# probe FILE CODEC MIN_WIDTH: the file's codec, frames and duration against the recording.
probe() {
  local codec width frames duration
  IFS=, read -r codec width frames < <(ffprobe -v error -select_streams v:0 -count_frames \
    -show_entries stream=codec_name,width,nb_read_frames -of csv=p=0 "$1")
  duration=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$1")
  [ "$codec" = "$2" ] || fail "$1: codec $codec (expected $2)"
  [ "${frames:-0}" -gt 0 ] || fail "$1: ${frames:-0} frames (expected > 0)"
  awk -v d="$duration" -v w="$wall" 'BEGIN{e = d - w; exit !(e <= 1 && e >= -1)}' ||
    fail "$1: $duration s long, recorded for $wall s (expected within 1 s)"
  [ "$width" = "$3" ] || fail "$1: $width px wide (expected $3)"
  echo "$(basename "$1"): $codec, $width px wide, $frames frames, $duration s (recorded $wall s)"
}
probe "$out/flight.mp4" h264 1280
probe "$out/flight.gif" gif 480
gif_bytes=$(stat -c %s "$out/flight.gif")
[ "$gif_bytes" -lt 3000000 ] || fail "flight.gif is $gif_bytes bytes (expected under 3 MB)"

# The vehicle's size on screen, in the screenshots taken in flight (not the
# last one: landed, the rotors idle in the colour map's blue-violet).
shopt -s nullglob
pngs=()
for f in "$out"/capture-*.png; do [[ "$f" == *-end.png ]] || pngs+=("$f"); done
[ "${#pngs[@]}" -gt 0 ] || fail "no screenshot taken in flight (expected one every 2 s)"
/usr/bin/python3 - "$MIN_ROTOR_PIXELS" "${pngs[@]}" <<'PY'
import colorsys, sys
from PIL import Image
need, files = int(sys.argv[1]), sys.argv[2:]
best = (0, '')
for f in files:
    im = Image.open(f).convert('RGB')
    n = 0
    for r, g, b in im.getdata():
        h, s, v = colorsys.rgb_to_hsv(r / 255, g / 255, b / 255)
        n += s > 0.35 and v > 0.3 and 290 <= h * 360 < 358
    print('%s: %dx%d, %d rotor-coloured pixels' % (f.rsplit('/', 1)[-1], im.size[0], im.size[1], n))
    best = max(best, (n, f))
if best[0] <= need:
    sys.exit('FAIL: at most %d rotor-coloured pixels in a screenshot (expected more than %d: the vehicle large in view)'
             % (best[0], need))
PY
echo "demo --video: mission completed, MP4 and GIF valid, GIF $gif_bytes bytes"
