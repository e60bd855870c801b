#!/usr/bin/env bash
# install_test.sh CMAKE BUILD_DIR BUILT_RAYTERM SOURCE_SCENES: `cmake --install` into a
# temporary prefix puts every file in its place, and the installed binary draws an installed
# scene (one that loads models/) exactly as the built one draws the source tree's.
set -euo pipefail
cmake=$1 build=$2 built=$3 scenes=$4
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
"$cmake" --install "$build" --prefix "$prefix" >/dev/null

for f in bin/rayterm share/man/man1/rayterm.1 share/rayterm/scenes/mesh.scene \
  share/rayterm/scenes/models/cube.obj share/bash-completion/completions/rayterm \
  share/zsh/site-functions/_rayterm share/doc/rayterm/README.md; do
  [[ -f $prefix/$f ]] || { echo "install: $f is missing" >&2; exit 1; }
done
[[ -x $prefix/bin/rayterm ]] || { echo "install: bin/rayterm is not executable" >&2; exit 1; }

# Run from an empty folder, so nothing is found relative to the source tree or the build.
cd "$prefix"
got=$("$prefix/bin/rayterm" render "$prefix/share/rayterm/scenes/mesh.scene" --size 20x6 \
  --color none)
want=$("$built" render "$scenes/mesh.scene" --size 20x6 --color none)
if [[ $got != "$want" ]]; then
  echo "install: the installed binary draws the installed scene differently:" >&2
  printf '%s\n' "$got" >&2
  exit 1
fi
[[ $("$prefix/bin/rayterm" --version) == "$("$built" --version)" ]]
echo "install: ok ($prefix)"
