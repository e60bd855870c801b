#!/usr/bin/env bash
# static_test.sh RAYTERM: a -DRAYTERM_STATIC=ON binary needs no shared library at all, so it
# runs on any x86-64 Linux it is copied to.
set -uo pipefail
bin=$1
if out=$(ldd "$bin" 2>&1); then
  if [[ $out != *"not a dynamic executable"* && $out != *"statically linked"* ]]; then
    echo "static: ldd lists libraries:" >&2
    echo "$out" >&2
    exit 1
  fi
fi
if command -v file >/dev/null && ! file -L "$bin" | grep -q 'statically linked'; then
  echo "static: $(file -L "$bin")" >&2
  exit 1
fi
"$bin" --version
