#!/usr/bin/env bash
# Writes every observable output of a rayterm binary into one folder, so that a refactoring
# can be checked byte for byte against the build before it:
#
#   tests/tools/snapshot_outputs.sh OLD/rayterm /tmp/before
#   tests/tools/snapshot_outputs.sh NEW/rayterm /tmp/after
#   diff -r /tmp/before /tmp/after && echo identical
#
# Recorded: the frame of every scene in scenes/ (and the embedded one) in every colour mode
# and cell kind, at two sizes, with and without shadows and supersampling; `trace` for a grid
# of pixels of every scene, with a light, and as a --rays file; the viewer scripts of
# tests/golden; the scene errors of a table of bad inputs; --help and --version.
# Not part of ctest: a tool for the developer, run by hand.
set -uo pipefail
bin=$(realpath "$1")
out=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
cd "$root"

run() { # NAME ARGS...: stdout, stderr and the exit status of one invocation
  local name=$1; shift
  "$bin" "$@" >"$out/$name.out" 2>"$out/$name.err"
  echo $? >"$out/$name.rc"
}

scenes=(scenes/*.scene)
for s in "${scenes[@]}" default; do
  b=$(basename "$s" .scene)
  arg=("$s"); [[ $s == default ]] && arg=()
  for size in 80x24 123x41; do
    run "render.$b.$size" render "${arg[@]}" --size "$size" --threads 1
    run "render.$b.$size.noshadow.best" render "${arg[@]}" --size "$size" --no-shadows \
      --quality best --threads 2
    for color in truecolor 256 16 none; do
      for cells in glyphs blocks quadrants sextants; do
        run "render.$b.$size.$color.$cells" render "${arg[@]}" --size "$size" --color "$color" \
          --cells "$cells"
      done
    done
    run "render.$b.$size.256.dither" render "${arg[@]}" --size "$size" --color 256 --dither \
      --tolerance 3
  done
  [[ $s == default ]] && continue
  for col in 0 7 19 33 40 41 52 66 79; do
    for row in 0 5 9 12 17 23; do
      run "trace.$b.pixel.$col.$row" trace "$s" --pixel "$col" "$row" --size 80x24 \
        --light 4 6 5
    done
  done
  run "trace.$b.ray" trace "$s" --ray 0 1 6 0 0 -1 --light 3 5 4
done

# A --rays file through every scene: a fan of rays from two eyes.
rays=$out/rays.in
: >"$rays"
for ox in -3 0 2.5; do
  for dx in -0.4 -0.13 0 0.21 0.5; do
    for dy in -0.5 -0.2 0 0.3; do echo "$ox 1.2 6 $dx $dy -1" >>"$rays"; done
  done
done
for s in "${scenes[@]}"; do run "trace.$(basename "$s" .scene).rays" trace "$s" --rays "$rays"; done

for script in tests/golden/script-*.txt; do
  b=$(basename "$script" .txt)
  ev=$(mktemp)
  grep '^=== step [1-9]' "$script" | sed 's/^=== step [0-9]*: \(.*\) ===$/\1/' >"$ev"
  run "events.$b" render --events "$ev"
  rm -f "$ev"
done
run keys.default render --keys 'xxjjw+?' --size 90x30

# Scene errors: each bad line alone in a file.
bad=$(mktemp -d)
i=0
while IFS= read -r line; do
  i=$((i + 1))
  printf '%s\n' "$line" >"$bad/bad$i.scene"
  (cd "$bad" && "$bin" render "bad$i.scene" >"$out/error.$i.out" 2>"$out/error.$i.err";
   echo $? >"$out/error.$i.rc")
done <<'LINES'
frobnicate 1 2 3
sphere center 0 0 0
sphere center 0 0 0 radius -1
sphere center 0 0 0 radius 1 radius 2
sphere center 0 0 nan radius 1
sphere center 0 0 1e31 radius 1
sphere center 0 0 0 radius 1 material nope
sphere center 0 0 0 radius 1 scale 0
sphere center 0 0 0 radius 1 scale 1e-20 scale 1e-20
plane point 0 0 0 normal 0 0 0
triangle v 0 0 0 v 1 0 0 v 2 0 0
triangle v 0 0 0 v 1 0 0
cylinder base 0 0 0 top 0 0 0 radius 1
cylinder base 0 0 0 top 0 1 0 radius 1 open 3
cone base 0 0 0 apex 0 1 0 radius 0
cone base 0 0 0 apex 0 1 0
camera eye 0 0 0 at 0 0 0
camera eye 0 0 5 at 0 0 0 up 0 0 1
camera fov 40 window 2 1
background 1 1
light spot position 1 1 1
light point color 1 1 1
light directional direction 0 0 0
material m color 1 1 1 shininess
end
group name g
mesh file nowhere.obj
mesh file /
sphere name a center 0 0 0 radius 1 rotate 0 0 0 30
LINES
printf 'sphere name a center 0 0 0 radius 1\nsphere name a center 1 0 0 radius 1\n' \
  >"$bad/dup.scene"
printf 'camera\ncamera\n' >"$bad/cam2.scene"
printf 'group name g scale 1e-20\n  sphere center 0 0 0 radius 1 scale 1e-20\nend\n' \
  >"$bad/nested.scene"
for f in dup cam2 nested; do
  (cd "$bad" && "$bin" render "$f.scene" >"$out/error.$f.out" 2>"$out/error.$f.err";
   echo $? >"$out/error.$f.rc")
done
rm -rf "$bad"
run error.missing render /nonexistent/x.scene
run error.directory render /tmp
run error.usage render --size 0x0
run error.color render --color purple
run error.cells render --cells hex
run error.quality render --quality ok
run help --help
run bench.help bench --help
run version --version
echo "wrote $(ls "$out" | wc -l) files to $out"
