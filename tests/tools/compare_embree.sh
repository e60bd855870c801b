#!/usr/bin/env bash
# rayterm's primary rays per second against Embree 3's rtcIntersect1, same rays, same
# meshes, one thread, timed alternately in one process (see compare_embree.cpp).
#
#     tests/tools/compare_embree.sh [BUILD_DIR] [MODEL.obj...]
#
# Besides the generated meshes (two spheres, long thin overlapping triangles), each OBJ
# file given is framed onto the same view and compared the same way.
# Not run by ctest or CI, and the product never depends on Embree: it needs Debian's
# libembree-dev (apt-get install -y libembree-dev; measured with 3.13) and a Release build
# of rayterm in BUILD_DIR (default build/), whose libraries it links.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
build="$root/build"
if [ $# -gt 0 ] && [ -d "$1" ]; then build="$1"; shift; fi
[ -f /usr/include/embree3/rtcore.h ] ||
  { echo "compare_embree: needs libembree-dev (apt-get install -y libembree-dev)" >&2; exit 1; }
[ -f "$build/src/bench/librayterm_bench.a" ] ||
  { echo "compare_embree: no rayterm build in $build (cmake --build it first)" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
g++ -std=c++20 -O2 -DNDEBUG -I"$root/src" "$here/compare_embree.cpp" \
  "$build/src/bench/librayterm_bench.a" "$build/src/render/librayterm_render.a" \
  "$build/src/scene/librayterm_scene.a" "$build/src/geometry/librayterm_geometry.a" \
  -lembree3 -lpthread -o "$work/compare_embree"
"$work/compare_embree" "$@"
