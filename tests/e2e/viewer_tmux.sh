#!/usr/bin/env bash
# End-to-end test of the viewer in a real terminal: tmux runs rayterm in a pane; we send keys
# and SGR mouse sequences, read the pane, and check with `stty -g` that the terminal settings
# after rayterm exits are exactly those before it started — after `q`, and after
# `kill -TERM`, `kill -INT` and `kill -HUP`. Skipped (exit 77) when tmux is absent.
#
# usage: viewer_tmux.sh RAYTERM SCENE
set -u
rayterm=$1
scene=$2
if ! command -v tmux >/dev/null 2>&1; then
  echo "SKIP: tmux is not installed (apt-get install tmux)"
  exit 77
fi

work=$(mktemp -d)
# Each run gets a tmux server of its own: reusing one socket right after kill-server races
# with the old server's exit ("server exited unexpectedly").
runs=0
socket="rayterm-e2e-$$-0"
cleanup() {
  for i in $(seq 0 "$runs"); do tmux -L "rayterm-e2e-$$-$i" kill-server >/dev/null 2>&1; done
  rm -rf "$work"
}
trap cleanup EXIT

failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# Waits until the pane shows TEXT (a fixed string), up to about 10 s.
wait_for() {
  local text=$1
  for _ in $(seq 1 100); do
    if tmux -L "$socket" capture-pane -p -t e2e 2>/dev/null | grep -qF -- "$text"; then
      return 0
    fi
    sleep 0.1
  done
  return 1
}

# Waits for a file to appear, up to about 10 s.
wait_file() {
  for _ in $(seq 1 100); do
    [ -s "$1" ] && return 0
    sleep 0.1
  done
  return 1
}

# One run: the pane's shell saves stty, runs rayterm (its pid into $work/pid), saves stty
# again, then waits so the pane stays readable.
start() {
  local name=$1
  rm -f "$work/before" "$work/after" "$work/pid"
  cat >"$work/run.sh" <<SCRIPT
stty -g > "$work/before"
"$rayterm" "$scene" < /dev/tty > /dev/tty &
echo \$! > "$work/pid"
wait \$!
echo \$? > "$work/status"
stty -g > "$work/after"
echo "e2e: rayterm ended"
sleep 30
SCRIPT
  tmux -L "$socket" kill-server >/dev/null 2>&1
  runs=$((runs + 1))
  socket="rayterm-e2e-$$-$runs"
  # A plain 256-colour terminal of 100x30; `-f /dev/null`: no user configuration.
  tmux -L "$socket" -f /dev/null new-session -d -s e2e -x 100 -y 30 \
    "TERM=screen-256color sh '$work/run.sh'"
  wait_file "$work/pid" || fail "$name: rayterm did not start"
}

# rayterm runs as a background job of a non-interactive sh so that its pid is known: without
# job control it stays in the tty's foreground process group, and the explicit < /dev/tty
# overrides the /dev/null that sh would give a background job's input.
check_restored() {
  local name=$1
  wait_file "$work/after" || { fail "$name: rayterm did not end"; return; }
  if ! cmp -s "$work/before" "$work/after"; then
    fail "$name: terminal settings changed: $(cat "$work/before") -> $(cat "$work/after")"
  else
    echo "ok: $name: stty -g is as before"
  fi
}

# 1. Click the snowman's belly, read the status line, quit with q.
start quit
if wait_for "? help  q quit"; then
  echo "ok: the viewer drew its status line"
  # SGR mouse: ESC [ < 0 ; COL ; ROW M (press) and m (release), 1-based cells.
  tmux -L "$socket" send-keys -t e2e -l $'\e[<0;51;15M\e[<0;51;15m'
  if wait_for "snowman/"; then
    echo "ok: a click selected $(tmux -L "$socket" capture-pane -p -t e2e | grep -oE 'snowman/[a-z/-]+' | head -1)"
  else
    fail "quit: no selection in the status line after a click"
    tmux -L "$socket" capture-pane -p -t e2e | tail -3
  fi
  # Drag to turn the selection, then the arrow keys orbit.
  tmux -L "$socket" send-keys -t e2e -l $'\e[<0;51;15M\e[<32;55;16M\e[<32;60;17M\e[<0;60;17m'
  tmux -L "$socket" send-keys -t e2e Left Left
  tmux -L "$socket" send-keys -t e2e -l q
else
  fail "quit: the viewer did not draw its status line"
  tmux -L "$socket" capture-pane -p -t e2e | tail -5
fi
check_restored quit
[ "$(cat "$work/status" 2>/dev/null)" = 0 ] || fail "quit: exit status $(cat "$work/status" 2>/dev/null)"

# 2-4. Signals: the terminal is restored and rayterm dies by the signal.
for sig in TERM INT HUP; do
  start "kill -$sig"
  if wait_for "? help  q quit"; then
    kill -"$sig" "$(cat "$work/pid")"
    check_restored "kill -$sig"
  else
    fail "kill -$sig: the viewer did not start"
  fi
done

# 5. Ctrl-Z under an interactive shell with job control: the terminal is restored while
# rayterm is stopped; `fg` brings the viewer back (it redraws), and `q` restores it again.
runs=$((runs + 1))
socket="rayterm-e2e-$$-$runs"
tmux -L "$socket" -f /dev/null new-session -d -s e2e -x 100 -y 30 "bash --norc --noprofile -i"
sleep 0.5
tmux -L "$socket" send-keys -t e2e "stty -g > '$work/z0'; TERM=screen-256color '$rayterm' '$scene'" Enter
if wait_for "? help  q quit"; then
  tmux -L "$socket" send-keys -t e2e C-z
  sleep 0.5
  tmux -L "$socket" send-keys -t e2e "stty -g > '$work/z1'; clear; fg" Enter
  wait_file "$work/z1"
  if cmp -s "$work/z0" "$work/z1"; then echo "ok: Ctrl-Z: stty -g is as before while stopped"
  else fail "Ctrl-Z: terminal settings not restored while stopped"; fi
  if wait_for "? help  q quit"; then echo "ok: fg: the viewer redrew"
  else fail "fg: the viewer did not redraw"; fi
  tmux -L "$socket" send-keys -t e2e q
  sleep 0.5
  tmux -L "$socket" send-keys -t e2e "stty -g > '$work/z2'" Enter
  wait_file "$work/z2"
  if cmp -s "$work/z0" "$work/z2"; then echo "ok: Ctrl-Z, fg, q: stty -g is as before"
  else fail "Ctrl-Z, fg, q: terminal settings changed"; fi
else
  fail "Ctrl-Z: the viewer did not start under bash"
fi

if [ "$failures" -ne 0 ]; then
  echo "$failures failed"
  exit 1
fi
echo "viewer end-to-end: all passed"
