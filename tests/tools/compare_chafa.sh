#!/usr/bin/env bash
# rayterm against chafa on the very same samples: bytes and error of each tool's frame.
#
#     tests/tools/compare_chafa.sh [RAYTERM] [COLSxROWS]
#
# Not run by ctest or CI: it needs Debian's chafa (apt-get install -y chafa; measured with
# 1.12.4) and python3. RAYTERM defaults to build/rayterm, the grid to 100x30 cells.
#
# For each sample layout (quadrants: 2x2 samples per cell, sextants: 2x3) rayterm renders
# the snowman in truecolor and writes its samples with --image; chafa is fed that PPM at the
# same grid:
#   --format symbols --colors full  character cells with 24-bit colour, chafa's default
#                                   symbols (block+border+space-wide-inverted) unless a row
#                                   below names others;
#   --size COLSxROWS --stretch      exactly that grid, one cell per rayterm cell: the samples
#                                   are not square (a cell is twice as tall as wide), so
#                                   keeping the PPM's aspect would squash the picture;
#   --animate off --polite on       one still frame, no terminal queries or mode changes.
# tests/tools/frame_error.py decodes both frames back to a colour per sample and takes the
# RMS difference from the PPM in 8-bit sRGB levels (box-drawing symbols, which only chafa
# uses, are decoded approximately; the script says how many cells had them).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
rayterm="${1:-$here/../../build/rayterm}"
grid="${2:-100x30}"
cols="${grid%x*}"
rows="${grid#*x}"
command -v chafa >/dev/null || { echo "compare_chafa: needs chafa (apt-get install -y chafa)" >&2; exit 1; }
[ -x "$rayterm" ] || { echo "compare_chafa: no rayterm at $rayterm (build it first)" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "snowman at ${cols}x${rows} cells, $(chafa --version | head -1)"
printf '%-10s %-44s %s\n' "samples" "frame" "result"
for cells in quadrants sextants; do
  "$rayterm" render --size "$grid" --color truecolor --cells "$cells" --image "$work/$cells.ppm" \
    > "$work/rayterm.$cells.txt"
  row() {  # LABEL FILE
    printf '%-10s %-44s %s\n' "$cells" "$1" \
      "$(python3 "$here/frame_error.py" "$2" "$work/$cells.ppm" "$cols" "$rows")"
  }
  row "rayterm --cells $cells" "$work/rayterm.$cells.txt"
  chafa_common=(--format symbols --colors full --size "$grid" --stretch --animate off
                --polite on)
  chafa "${chafa_common[@]}" "$work/$cells.ppm" > "$work/chafa.default.txt"
  row "chafa (default symbols)" "$work/chafa.default.txt"
  chafa "${chafa_common[@]}" --work 9 "$work/$cells.ppm" > "$work/chafa.w9.txt"
  row "chafa --work 9" "$work/chafa.w9.txt"
  chafa "${chafa_common[@]}" --symbols block+space "$work/$cells.ppm" > "$work/chafa.block.txt"
  row "chafa --symbols block+space" "$work/chafa.block.txt"
  chafa "${chafa_common[@]}" --symbols sextant+block+space "$work/$cells.ppm" \
    > "$work/chafa.sextant.txt"
  row "chafa --symbols sextant+block+space" "$work/chafa.sextant.txt"
done
