#!/usr/bin/env bash
# End-to-end test of the terminal queries in tmux (3.3a tells a cell size and answers DA1, but
# not XTGETTCAP): `render` to the pane and the viewer both ask, no reply byte shows on the
# screen or reaches the shell, the sentinel ends the wait (it is not the 150 ms budget), the
# terminal settings are as before, and `f` tells where the aspect and colours came from.
# Skipped (exit 77) when tmux is absent.
#
# usage: query_tmux.sh RAYTERM SCENE
set -u
rayterm=$1
scene=$2
. "$(dirname "$0")/e2e_lib.sh"
require_tmux

# Pieces of the queries and of any reply: none may be on the screen.
stray='\[\?|[0-9];[0-9]*c|\+r|\+q|16t|524742|5463|\^\['

# 1. `render` to the pane, with a terminal on stdin: it asks, then writes the frame.
cat >"$work/render.sh" <<SCRIPT
stty -g > "$work/before"
"$rayterm" render "$scene" --size 40x8 --color none --stats < /dev/tty > /dev/tty 2> "$work/err"
echo \$? > "$work/status"
stty -g > "$work/after"
echo "e2e: render ended"
sleep 30
SCRIPT
start_pane 100 30 "TERM=screen-256color sh '$work/render.sh'"
if wait_for "e2e: render ended"; then
  answer=$(grep '^rayterm: terminal' "$work/err")
  echo "info: $answer"
  case $answer in
    "rayterm: terminal answered in "*) echo "ok: render: the sentinel came and ended the wait" ;;
    *) fail "render: no answer line on stderr: $(cat "$work/err")" ;;
  esac
  # "answered" says the DA1 sentinel ended the wait; how long it took is load, not behaviour
  # (a timed check would fail on a busy machine), so it is printed above, not tested.
  if pane | grep -qE "$stray"; then
    fail "render: reply bytes on the screen:"
    pane | grep -E "$stray" | head -3
  else
    echo "ok: render: no stray bytes on the screen"
  fi
  cmp -s "$work/before" "$work/after" && echo "ok: render: stty -g is as before" ||
    fail "render: terminal settings changed"
  [ "$(cat "$work/status")" = 0 ] || fail "render: exit status $(cat "$work/status")"
else
  fail "render did not end"
  pane | tail -5
fi

# 2. The viewer: it asks before its first frame; `f` shows the aspect and colour mode in use
# and their sources; nothing of the replies is on the screen, before or after `q`.
cat >"$work/view.sh" <<SCRIPT
"$rayterm" "$scene" < /dev/tty > /dev/tty
echo "e2e: viewer ended"
sleep 30
SCRIPT
# Wide enough for the whole status line.
start_pane 160 30 "TERM=screen-256color sh '$work/view.sh'"
if wait_for "? help  q quit"; then
  keys -l f
  if wait_for "aspect"; then
    line=$(pane | grep -F "aspect")
    echo "info: status line: $line"
    echo "$line" | grep -qE '256 \(environment\) blocks, aspect [0-9.]+ \((default|terminal)\)' &&
      echo "ok: viewer: f shows the colour mode, the aspect and their sources" ||
      fail "viewer: f shows no sources: $line"
  else
    fail "viewer: f showed no aspect"
  fi
  pane | grep -qE "$stray" && fail "viewer: reply bytes on the screen" ||
    echo "ok: viewer: no stray bytes on the screen"
  keys -l q
  if wait_for "e2e: viewer ended"; then
    pane | grep -qE "$stray" && fail "viewer: reply bytes reached the shell" ||
      echo "ok: viewer: no stray bytes after it ended"
  else
    fail "viewer did not end"
  fi
else
  fail "the viewer did not draw its status line"
  pane | tail -5
fi

finish "all query end-to-end checks passed"
