#!/usr/bin/env bash
# The loading bar end to end. A file read through a FIFO fed in two halves, with a pause
# between, takes longer than the bar's half second to load. When stderr is not a terminal the
# bar never shows: stderr stays empty and the frame is the one of the same file read at once,
# for a model opened directly, a model named by a `.scene` file's `mesh` line, and an NFF
# file (rendered, and through `stats`). In tmux, with stderr the pane, the bar shows under the
# name of the file being read and is erased once the load ends. The tmux part is skipped
# (exit 77 when nothing else failed) when tmux is absent.
#
# usage: progress_tmux.sh RAYTERM MODEL.obj FILE.nff
set -u
rayterm=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")  # absolute: the cases change folder
model=$2
nff=$3
. "$(dirname "$0")/e2e_lib.sh"

# The same files twice: in file/ as they are, in pipe/ the model and the NFF file as FIFOs
# (the scene is a regular file in both, naming its folder's m.obj).
mkdir "$work/file" "$work/pipe"
cp "$model" "$work/file/m.obj"
cp "$nff" "$work/file/n.nff"
printf 'light point position -4 6 5\nmesh name m file m.obj\n' >"$work/file/s.scene"
cp "$work/file/s.scene" "$work/pipe/s.scene"
mkfifo "$work/pipe/m.obj" "$work/pipe/n.nff"

# Writes FILE's first half into the FIFO of the same name in pipe/, waits PAUSE seconds,
# then writes the rest (in the background: the FIFO waits for its reader).
feeder=""
feed() {
  local size half
  size=$(wc -c <"$work/file/$1")
  half=$((size / 2))
  { head -c "$half" "$work/file/$1"; sleep "$2"; tail -c +$((half + 1)) "$work/file/$1"; } \
    >"$work/pipe/$1" &
  feeder=$!
}
# After the reader ended: a feeder still waiting (the reader failed early) is stopped.
stop_feed() {
  kill "$feeder" 2>/dev/null
  wait "$feeder" 2>/dev/null
}

# 1. Not a terminal: nothing on stderr, the frame as from the regular file.
# case: NAME FED-FILE ARGS... (ARGS name a file in the current folder).
slow_without_terminal() {
  local name=$1 fed=$2 before=$failures
  shift 2
  (cd "$work/file" && "$rayterm" "$@" >"$work/expected" 2>/dev/null)
  feed "$fed" 1.5
  (cd "$work/pipe" && "$rayterm" "$@" >"$work/got" 2>"$work/err")
  local status=$?
  stop_feed
  [ "$status" = 0 ] || fail "$name: exit status $status"
  [ -s "$work/err" ] && fail "$name: stderr is not empty: $(od -c "$work/err" | head -3)"
  cmp -s "$work/expected" "$work/got" || fail "$name: not the frame of the file read at once"
  [ "$failures" = "$before" ] && echo "ok: $name: no bar when stderr is not a terminal"
}
slow_without_terminal "model" m.obj render --size 30x10 m.obj
slow_without_terminal "scene's mesh line" m.obj render --size 30x10 s.scene
slow_without_terminal "NFF file" n.nff render --size 30x10 n.nff
feed n.nff 1.5
if (cd "$work/pipe" && "$rayterm" stats n.nff >/dev/null 2>"$work/err"); then
  [ -s "$work/err" ] && fail "stats: stderr is not empty: $(od -c "$work/err" | head -3)" ||
    echo "ok: stats: no bar when stderr is not a terminal"
else
  fail "stats: failed: $(cat "$work/err")"
fi
stop_feed

require_tmux

# 2. In tmux: the bar while the load waits, named after the file read, then erased.
# case: NAME FED-FILE SHOWN ARGS...: SHOWN is what the bar must say.
slow_in_pane() {
  local name=$1 fed=$2 shown=$3
  shift 3
  rm -f "$work/status"
  feed "$fed" 3
  printf 'cd %q && %q %s >%q; echo $? >%q; sleep 30\n' "$work/pipe" "$rayterm" "$*" \
    "$work/got" "$work/status" >"$work/run.sh"
  start_pane 100 10 "sh '$work/run.sh'"
  if wait_for "$shown"; then
    echo "ok: $name: the bar shows: $(pane | grep -F "$shown" | head -1)"
  else
    fail "$name: no bar saying '$shown'"
    pane | head -3
  fi
  wait_file "$work/status" || fail "$name: rayterm did not end"
  stop_feed
  [ "$(cat "$work/status")" = 0 ] || fail "$name: exit status $(cat "$work/status")"
  if pane | grep -qE "reading|parsing"; then
    fail "$name: the bar was not erased: $(pane | grep -E 'reading|parsing')"
  else
    echo "ok: $name: the bar is erased at the end"
  fi
}
slow_in_pane "model" m.obj "reading m.obj (" render --size 30x10 m.obj
slow_in_pane "scene's mesh line" m.obj "reading m.obj (" render --size 30x10 s.scene
slow_in_pane "NFF file" n.nff "reading n.nff (" render --size 30x10 n.nff
slow_in_pane "stats" n.nff "reading n.nff (" stats n.nff

finish "all loading-bar checks passed"
