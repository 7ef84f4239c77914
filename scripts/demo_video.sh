# shellcheck shell=bash
# scripts/demo --video: records the rviz window with ffmpeg (x11grab) into an
# MP4 (H.264) and turns it into a small GIF, then checks both with ffprobe.
# Sourced by scripts/demo (not a command of its own); uses its OUT, DISPLAY
# and log, and sets FFMPEG_PID.
#
#   video_start WxH+X+Y   start recording that part of the screen
#   video_stop            end the recording (ffmpeg's own 'q': it writes the
#                         MP4's index and exits 0); no-op when not recording
#   video_finish          the GIF, the ffprobe checks, video.txt; returns 0
#                         only if ffmpeg exited 0 and both files pass

VIDEO_FPS=10            # frames per second of both files
VIDEO_MP4_WIDTH=1280    # [px]; the heights keep the aspect ratio
VIDEO_GIF_WIDTH=480     # [px]
VIDEO_MAX_SKEW_S=1      # a file's duration may differ this much from the wall time recorded
VIDEO_T0="" VIDEO_T1="" VIDEO_RC="" VIDEO_SIZE=""

video_start() {
    local geom="$1" w h x y
    if ! [[ "$geom" =~ ^([0-9]+)x([0-9]+)\+([0-9]+)\+([0-9]+)$ ]]; then
        log "video: no rviz window geometry to record ('$geom')"; VIDEO_RC=2; return 1
    fi
    # H.264 in yuv420p wants even sizes.
    w=$((BASH_REMATCH[1] / 2 * 2)) h=$((BASH_REMATCH[2] / 2 * 2)) x=${BASH_REMATCH[3]} y=${BASH_REMATCH[4]}
    VIDEO_SIZE="${w}x${h}"
    rm -f "$OUT/.ffmpeg-in" "$OUT/flight.mp4"
    mkfifo "$OUT/.ffmpeg-in" || { VIDEO_RC=2; return 1; }
    exec 4<>"$OUT/.ffmpeg-in"   # read-write: opening it never blocks, and 'q' goes in later
    # Encoded at 1280 px wide with x264's cheapest settings (no lookahead): on
    # a busy machine a slower preset fell so far behind that a 12 s recording
    # held one frame. Frames are stamped by the X grab, so a late encode does
    # not stretch time.
    ffmpeg -hide_banner -loglevel warning -y -f x11grab -draw_mouse 0 -framerate "$VIDEO_FPS" \
        -video_size "$VIDEO_SIZE" -i "$DISPLAY+$x,$y" -vf "scale=$VIDEO_MP4_WIDTH:-2" \
        -c:v libx264 -preset ultrafast -tune zerolatency -crf 30 -pix_fmt yuv420p \
        -movflags +faststart "$OUT/flight.mp4" <&4 >"$OUT/ffmpeg.log" 2>&1 &
    FFMPEG_PID=$!
    # The recording starts when ffmpeg opens its output, after its first
    # grabs (its start-up is not part of the file's duration).
    local i
    for ((i = 0; i < 100; i++)); do
        [ -e "$OUT/flight.mp4" ] && break
        kill -0 "$FFMPEG_PID" 2>/dev/null || break
        sleep 0.1
    done
    VIDEO_T0=$(date +%s.%N)
    log "video: recording the rviz window ($VIDEO_SIZE at +$x+$y, $VIDEO_FPS fps) into $OUT/flight.mp4 ($VIDEO_MP4_WIDTH px wide)"
}

video_stop() {
    [ -n "$FFMPEG_PID" ] || return 0
    local i
    VIDEO_T1=$(date +%s.%N)
    echo q >&4 2>/dev/null || true
    for ((i = 0; i < 150; i++)); do
        kill -0 "$FFMPEG_PID" 2>/dev/null || break
        sleep 0.1
    done
    if kill -0 "$FFMPEG_PID" 2>/dev/null; then
        log "video: ffmpeg still running 15 s after 'q': stopping it"
        kill -TERM "$FFMPEG_PID" 2>/dev/null || true
    fi
    VIDEO_RC=0
    wait "$FFMPEG_PID" || VIDEO_RC=$?
    FFMPEG_PID=""
    exec 4>&-
    rm -f "$OUT/.ffmpeg-in"
    log "video: ffmpeg exited with status $VIDEO_RC after $(awk -v a="$VIDEO_T0" -v b="$VIDEO_T1" 'BEGIN{printf "%.1f", b - a}') s"
}

# video_probe FILE: "CODEC FRAMES DURATION WIDTH HEIGHT" of FILE's first video stream (frames counted by decoding)
video_probe() {
    local codec frames width height duration
    IFS=, read -r codec width height frames < <(ffprobe -v error -select_streams v:0 -count_frames \
        -show_entries stream=codec_name,width,height,nb_read_frames -of csv=p=0 "$1" 2>>"$OUT/ffmpeg.log")
    duration=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$1" 2>>"$OUT/ffmpeg.log")
    echo "${codec:-none} ${frames:-0} ${duration:-0} ${width:-0} ${height:-0}"
}

# video_check NAME FILE CODEC WALL: "" when FILE is CODEC with frames and a
# duration within VIDEO_MAX_SKEW_S of WALL seconds, else what is wrong; the
# figures go to video.txt either way.
video_check() {
    local name="$1" file="$2" want="$3" wall="$4" codec frames duration width height bytes
    [ -s "$file" ] || { echo "$name: $file missing or empty"; return; }
    read -r codec frames duration width height <<<"$(video_probe "$file")"
    bytes=$(stat -c %s "$file")
    echo "$name: $codec ${width}x${height} $frames frames $duration s $bytes bytes" >>"$OUT/video.txt"
    if [ "$codec" != "$want" ]; then echo "$name: codec $codec (expected $want)"; return; fi
    case "$frames" in ''|*[!0-9]*|0) echo "$name: $frames frames (expected > 0)"; return ;; esac
    awk -v d="$duration" -v w="$wall" -v m="$VIDEO_MAX_SKEW_S" 'BEGIN{e = d - w; exit !(e <= m && e >= -m)}' ||
        echo "$name: duration $duration s, recorded for $wall s of wall time (expected within $VIDEO_MAX_SKEW_S s)"
}

video_finish() {
    local wall wrong=()
    : >"$OUT/video.txt"
    if [ -z "$VIDEO_RC" ]; then
        echo "no recording: the rviz window never came up" >>"$OUT/video.txt"; return 1
    fi
    if [ "$VIDEO_RC" != 0 ]; then
        echo "ffmpeg (x11grab -> H.264) exited with status $VIDEO_RC" >>"$OUT/video.txt"; return 1
    fi
    wall=$(awk -v a="$VIDEO_T0" -v b="$VIDEO_T1" 'BEGIN{printf "%.2f", b - a}')
    echo "recorded: $wall s of wall time" >>"$OUT/video.txt"
    # A palette of the whole clip (diff: weighted to what moves), then the
    # frames mapped onto it with ordered dithering, which compresses better
    # than error diffusion.
    if ! nice -n 10 ffmpeg -hide_banner -loglevel warning -y -i "$OUT/flight.mp4" -vf \
        "fps=$VIDEO_FPS,scale=$VIDEO_GIF_WIDTH:-1:flags=lanczos,split[a][b];[a]palettegen=max_colors=128:stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=3" \
        "$OUT/flight.gif" >>"$OUT/ffmpeg.log" 2>&1; then
        echo "ffmpeg (MP4 -> GIF) failed" >>"$OUT/video.txt"; return 1
    fi
    local w
    w="$(video_check mp4 "$OUT/flight.mp4" h264 "$wall")"; [ -z "$w" ] || wrong+=("$w")
    w="$(video_check gif "$OUT/flight.gif" gif "$wall")"; [ -z "$w" ] || wrong+=("$w")
    if [ "${#wrong[@]}" -gt 0 ]; then
        printf 'FAILED %s\n' "${wrong[@]}" >>"$OUT/video.txt"
        return 1
    fi
    return 0
}
