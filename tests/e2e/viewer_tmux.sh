#!/usr/bin/env bash
# End-to-end test of the viewer in a real terminal: tmux runs rayterm in a pane; we send keys
# and SGR mouse sequences, read the pane, and check with `stty -g` that the terminal settings
# after rayterm exits are exactly those before it started — after `q`, and after
# `kill -TERM`, `-INT`, `-HUP`, `-XCPU`, `-USR1` and `-ALRM`. Skipped (exit 77) when tmux is
# absent.
#
# usage: viewer_tmux.sh RAYTERM SCENE
set -u
rayterm=$1
scene=$2
. "$(dirname "$0")/e2e_lib.sh"
require_tmux

# One run: the pane's shell saves stty, runs rayterm (its pid into $work/pid), saves stty
# again, then waits so the pane stays readable.
start() {
  local name=$1
  rm -f "$work/before" "$work/after" "$work/pid"
  cat >"$work/run.sh" <<SCRIPT
stty -g > "$work/before"
env --default-signal=INT,QUIT "$rayterm" "$scene" < /dev/tty > /dev/tty &
echo \$! > "$work/pid"
wait \$!
echo \$? > "$work/status"
stty -g > "$work/after"
echo "e2e: rayterm ended"
sleep 30
SCRIPT
  # A plain 256-colour terminal of 100x30, with no user configuration.
  start_pane 100 30 "TERM=screen-256color sh '$work/run.sh'"
  wait_file "$work/pid" || fail "$name: rayterm did not start"
}

# rayterm runs as a background job of a non-interactive sh so that its pid is known: without
# job control it stays in the tty's foreground process group, and the explicit < /dev/tty
# overrides the /dev/null that sh would give a background job's input. Such a job starts
# with SIGINT and SIGQUIT ignored, which rayterm leaves ignored as asked: `env
# --default-signal` gives them their default action back, as an interactive shell would.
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
  keys -l $'\e[<0;51;15M\e[<0;51;15m'
  if wait_for "snowman/"; then
    echo "ok: a click selected $(pane | grep -oE 'snowman/[a-z/-]+' | head -1)"
  else
    fail "quit: no selection in the status line after a click"
    pane | tail -3
  fi
  # Drag to turn the selection, then the arrow keys orbit.
  keys -l $'\e[<0;51;15M\e[<32;55;16M\e[<32;60;17M\e[<0;60;17m'
  keys Left Left
  keys -l q
else
  fail "quit: the viewer did not draw its status line"
  pane | tail -5
fi
check_restored quit
status=$(cat "$work/status" 2>/dev/null)
[ "$status" = 0 ] || fail "quit: exit status $status"

# 2-7. Signals: the terminal is restored (stty, and tmux's view of the modes: alternate screen
# off, mouse reporting off, cursor shown) and rayterm dies by the signal (status 128 + N).
# XCPU is what a CPU limit (`ulimit -t`) sends; USR1 and ALRM end a process by default too.
for sig in TERM INT HUP XCPU USR1 ALRM; do
  start "kill -$sig"
  if wait_for "? help  q quit"; then
    kill -"$sig" "$(cat "$work/pid")"
    check_restored "kill -$sig"
    modes=$(tmux -L "$socket" display -p -t e2e '#{alternate_on}/#{mouse_any_flag}/#{cursor_flag}')
    [ "$modes" = 0/0/1 ] || fail "kill -$sig: alternate/mouse/cursor are $modes, not 0/0/1"
    status=$(cat "$work/status" 2>/dev/null)
    expected=$((128 + $(kill -l "$sig")))
    [ "$status" = "$expected" ] || fail "kill -$sig: exit status $status, not $expected"
  else
    fail "kill -$sig: the viewer did not start"
  fi
done

# 5. Ctrl-Z under an interactive shell with job control: the terminal is restored while
# rayterm is stopped; `fg` brings the viewer back (it redraws), and `q` restores it again.
start_pane 100 30 "bash --norc --noprofile -i"
sleep 0.5
keys "stty -g > '$work/z0'; TERM=screen-256color '$rayterm' '$scene'" Enter
if wait_for "? help  q quit"; then
  keys C-z
  sleep 0.5
  keys "stty -g > '$work/z1'; clear; fg" Enter
  wait_file "$work/z1"
  if cmp -s "$work/z0" "$work/z1"; then echo "ok: Ctrl-Z: stty -g is as before while stopped"
  else fail "Ctrl-Z: terminal settings not restored while stopped"; fi
  if wait_for "? help  q quit"; then echo "ok: fg: the viewer redrew"
  else fail "fg: the viewer did not redraw"; fi
  keys q
  sleep 0.5
  keys "stty -g > '$work/z2'" Enter
  wait_file "$work/z2"
  if cmp -s "$work/z0" "$work/z2"; then echo "ok: Ctrl-Z, fg, q: stty -g is as before"
  else fail "Ctrl-Z, fg, q: terminal settings changed"; fi
else
  fail "Ctrl-Z: the viewer did not start under bash"
fi

finish "viewer end-to-end: all passed"
