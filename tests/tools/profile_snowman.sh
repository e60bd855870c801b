#!/usr/bin/env bash
# Where the instructions of one snowman frame go: primary rays, shadow rays, shading,
# sampling and encoding, as shares of the whole run, counted by callgrind.
#
#     tests/tools/profile_snowman.sh [BUILD_DIR] [COLSxROWS]
#
# Not run by ctest or CI: it needs valgrind (apt-get install -y valgrind) and a Release build
# of rayterm in BUILD_DIR (default build/). The frame is `rayterm render` of the shipped
# snowman, blocks, truecolour, one thread, 480x144 cells (480x288 samples) by default.
# Instruction counts are exact and repeatable, unlike times on a shared machine; they weigh
# a cache miss like any instruction, so they are a breakdown, not a timing.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
build="${1:-$root/build}"
size="${2:-480x144}"
command -v valgrind >/dev/null ||
  { echo "profile_snowman: needs valgrind (apt-get install -y valgrind)" >&2; exit 1; }
[ -x "$build/rayterm" ] || { echo "profile_snowman: no rayterm in $build" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$build/rayterm" render \
  "$root/scenes/snowman.scene" --size "$size" --cells blocks --color truecolor --threads 1 \
  --out /dev/null --stats 2>"$work/valgrind.log"
callgrind_annotate --inclusive=yes --threshold=100 "$work/cg.out" >"$work/inclusive.txt"

# Each row: a name, then the functions (inclusive counts) added or taken away. Functions are
# matched by the start of their demangled name, up to the parameter list.
python3 - "$work/inclusive.txt" "$work/valgrind.log" <<'EOF'
import json
import re
import sys

stats = json.loads(next(ln for ln in open(sys.argv[2]) if ln.startswith("{")))
n_primary, n_shadow = stats["rays.primary"], stats["rays.shadow"]

counts = {}
for line in open(sys.argv[1]):
    m = re.match(r"\s*([\d,]+) \([\s\d.]+%\)\s+(?:[^\s:]*:)?(.*?) \[", line)
    if m:
        counts.setdefault(m.group(2), int(m.group(1).replace(",", "")))
    elif "PROGRAM TOTALS" in line:
        total = int(line.split()[0].replace(",", ""))

def of(prefix):
    # The function itself, not the lambdas inside it (their counts are part of its own).
    return sum(n for name, n in counts.items()
               if name.startswith(prefix + "(") and "{lambda" not in name)

primary = of("rt::Scene::intersect")
shade = of("rt::shade")
occluded = of("rt::Scene::occluded")
shadow_ray = of("rt::make_shadow_ray")
pattern = of("rt::(anonymous namespace)::Tracer::pattern_mean")
render = of("rt::render")
cells = of("rt::encode_cells")
frame = sum(n for name, n in counts.items()
            if name.startswith("rt::encode_frame[abi:cxx11](rt::CellGrid const&, rt::Frame")
            and "{lambda" not in name)
# A shape that overrides the counted query (called with --stats) is measured there.
shapes = sum(of(f"rt::{s}::intersect_counted") or of(f"rt::{s}::intersect")
             for s in ("Plane", "Sphere", "Cylinder", "Cone"))
rows = [
    ("primary rays: Scene::intersect (walk, shapes, hit record)", primary),
    ("shadow rays: make_shadow_ray + Scene::occluded", shadow_ray + occluded),
    ("shading: shade() without its shadow rays", shade - occluded - shadow_ray),
    ("sampling: camera rays, pattern means, the image", render - primary - shade),
    ("encoding: samples to cells, cells to bytes", cells + frame),
    ("the rest: start-up, parse, scene build, output", total - render - cells - frame),
]
print(f"{'where':60} {'instructions':>14} {'share':>7}")
for name, n in rows:
    print(f"{name:60} {n:>14,} {100 * n / total:6.1f}%")
print(f"{'total':60} {total:>14,} {100.0:6.1f}%")
rays = n_primary + n_shadow
walk = primary + occluded - shapes
print(f"\n{n_primary:,} primary rays, {primary / n_primary:.0f} instructions each; "
      f"{n_shadow:,} shadow rays, {(shadow_ray + occluded) / n_shadow:.0f} each")
print(f"per ray of either kind: {shapes / rays:.0f} in the shapes' intersect (plane, sphere,"
      f" cylinder, cone), {walk / rays:.0f} in the rest (scene walk, box tests, per-ray set-up,"
      f" hit records): the shapes are {100 * shapes / (shapes + walk):.0f}% of it")
EOF
