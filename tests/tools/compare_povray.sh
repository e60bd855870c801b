#!/usr/bin/env bash
# The snowman with shadows in rayterm and in POV-Ray 3.7, same scene, same size, one thread:
# checks that the pictures agree and prints each program's own trace time and their ratio.
#
#     tests/tools/compare_povray.sh [BUILD_DIR] [RUNS]
#
# Not run by ctest or CI, and the product never depends on POV-Ray: it needs Debian's povray
# (apt-get install -y povray), python3, and a Release build of rayterm in BUILD_DIR (default
# build/). compare_povray.py writes scenes/snowman.scene in POV's language (z mirrored, the
# horizontal angle) and compares the two PPMs. Times: POV-Ray's "Trace Time" and rayterm's
# --stats ms.render, both wall clock, the median of RUNS (default 7) runs taken alternately;
# on a loaded machine compare also the CPU times: POV's own figure for its trace (whole
# milliseconds at best) and our process's user + system time less that of a 1x1 frame
# (start-up and parsing), which still holds the encoding: an upper bound. Neither figure
# holds the writing of a picture file: the timed runs of ours write none (the PPM, exact
# sRGB for every sample, cost more than the encoding), and one more run writes the picture.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
build="${1:-$root/build}"
runs="${2:-7}"
rayterm="$build/rayterm"
command -v povray >/dev/null ||
  { echo "compare_povray: needs povray (apt-get install -y povray)" >&2; exit 1; }
[ -x "$rayterm" ] || { echo "compare_povray: no rayterm in $build (build it first)" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
scene="$root/scenes/snowman.scene"
status=0

median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

# rayterm's process CPU time in ms (user + system) for a frame of COLSxROWS cells; the
# statistics go to $work/stats.json.
our_cpu_ms() {
  local TIMEFORMAT='%U %S'
  { time "$rayterm" render "$scene" --size "$1" --cells blocks --color truecolor --threads 1 \
    --out /dev/null --stats 2>"$work/stats.json"; } 2>"$work/time"
  awk '{ print ($1 + $2) * 1000 }' "$work/time"
}

# The CPU time of a 1x1 frame: start-up, parsing and exit, taken off every frame's below.
: >"$work/base_cpu"
for _ in $(seq "$runs"); do our_cpu_ms 1x1 >>"$work/base_cpu"; done
base_cpu="$(median <"$work/base_cpu")"

printf '%-8s %10s %10s %7s %10s %10s %7s %10s %10s\n' size "POV ms" "ours ms" ratio \
  "POV CPU" "ours CPU" ratio "POV shadow" "our shadow"
for size in 160x96 480x288; do
  w="${size%x*}" h="${size#*x}"
  python3 "$here/compare_povray.py" scene "$scene" "$work/snowman.pov" "$w" "$h"
  : >"$work/pov_ms"; : >"$work/pov_cpu"; : >"$work/our_ms"; : >"$work/our_cpu"
  for _ in $(seq "$runs"); do
    # POV-Ray: no antialiasing, no display, one work thread, PPM out, statistics on stderr.
    (cd "$work" && povray +I"$work/snowman.pov" +O"$work/pov.ppm" +FP +W"$w" +H"$h" +WT1 \
      -A -D -V +GS 2>"$work/pov.log")
    sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$work/pov.log" |
      awk '{ print $1 * 1000 }' >>"$work/pov_ms"
    grep -A1 'Trace Time:' "$work/pov.log" | sed -n 's/.*with \([0-9.]*\) CPU-seconds.*/\1/p' |
      awk '{ print $1 * 1000 }' >>"$work/pov_cpu"
    # rayterm: blocks (1x2 samples per cell) make a W x H picture of square samples.
    our_cpu_ms "${w}x$((h / 2))" | awk -v b="$base_cpu" '{ print $1 - b }' >>"$work/our_cpu"
    sed -n 's/.*"ms.render": *\([0-9.]*\).*/\1/p' "$work/stats.json" >>"$work/our_ms"
  done
  # The picture of the same frame, untimed.
  "$rayterm" render "$scene" --size "${w}x$((h / 2))" --cells blocks --color truecolor \
    --threads 1 --image "$work/ours.ppm" --out /dev/null
  pov_shadow="$(sed -n 's/.*Shadow Ray Tests: *\([0-9]*\).*/\1/p' "$work/pov.log")"
  our_shadow="$(sed -n 's/.*"rays.shadow": *\([0-9]*\).*/\1/p' "$work/stats.json")"
  pov="$(median <"$work/pov_ms")" ours="$(median <"$work/our_ms")"
  pov_cpu="$(median <"$work/pov_cpu")" our_cpu="$(median <"$work/our_cpu")"
  printf '%-8s %10.2f %10.2f %6.2fx %10.0f %10.0f %6.2fx %10s %10s\n' "$size" "$pov" "$ours" \
    "$(awk -v a="$pov" -v b="$ours" 'BEGIN { print a / b }')" "$pov_cpu" "$our_cpu" \
    "$(awk -v a="$pov_cpu" -v b="$our_cpu" 'BEGIN { print (b > 0 ? a / b : 0) }')" \
    "$pov_shadow" "$our_shadow"
  # The pictures must agree, and both programs must have cast the same shadow rays (POV's
  # "Shadow Ray Tests" count one per light per lit point, as ours do).
  python3 "$here/compare_povray.py" compare "$work/ours.ppm" "$work/pov.ppm" | sed 's/^/  /' ||
    status=1
  [ "$pov_shadow" = "$our_shadow" ] || { echo "  shadow ray counts differ"; status=1; }
  # KEEP=DIR keeps both pictures and the POV scene of each size there.
  if [ -n "${KEEP:-}" ]; then
    cp "$work/ours.ppm" "$KEEP/rayterm-$size.ppm"
    cp "$work/pov.ppm" "$KEEP/povray-$size.ppm"
    cp "$work/snowman.pov" "$KEEP/snowman-$size.pov"
  fi
done
exit "$status"
