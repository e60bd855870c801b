#!/usr/bin/env bash
# Recordings end to end. Without a terminal: a path that cannot be written gives an error and
# exit status 1 and writes nothing; --record without a terminal is refused (2) and creates
# nothing. In tmux (skipped, exit 77, when it is absent): a script's recording, its output
# events written into a pane of the header's size, leaves the script's last frame on the
# screen (plain glyphs, and 256-colour blocks); `--record` of a short viewer session gives a
# valid file ("i" events only with --record-input); a write error during the session ends
# it with a message, exit status 1 and the terminal settings restored.
#
# usage: cast_tmux.sh RAYTERM CAST_TOOL SCENE
set -u
rayterm=$1
cast_tool=$2
scene=$3
. "$(dirname "$0")/e2e_lib.sh"

# Bad paths: a clear error, the status, and nothing written anywhere.
out=$("$rayterm" render "$scene" --size 20x6 --cast "$work/no/such/dir/x.cast" 2>"$work/err")
[ $? -eq 1 ] || fail "render --cast to a missing folder: exit status is not 1"
[ -z "$out" ] || fail "render --cast to a missing folder wrote to stdout"
grep -qF "rayterm: error: cannot write '$work/no/such/dir/x.cast'" "$work/err" ||
  fail "render --cast to a missing folder: no clear error ($(cat "$work/err"))"
out=$("$rayterm" "$scene" --record "$work/r.cast" </dev/null 2>"$work/err")
[ $? -eq 2 ] || fail "--record without a terminal: exit status is not 2"
[ -z "$out" ] && [ ! -e "$work/r.cast" ] || fail "--record without a terminal wrote something"

require_tmux

# Programs may not switch to the alternate screen, so the screen they leave stays readable
# after they restore the terminal.
printf 'set-window-option -g alternate-screen off\n' >"$work/tmux.conf"
E2E_TMUX_CONF=$work/tmux.conf
# A pane of COLSxROWS running COMMAND.
start_cast_pane() { start_pane "$1" "$2" "TERM=screen-256color LC_ALL=C.UTF-8 sh -c '$3'"; }
screen() { pane | sed 's/ *$//'; }

# 1. A script's recording replays to its last frame.
printf 'Left\ndrag 4 5 12 5 4\nclick 20 7\ng\nx\n?\nq\n' >"$work/tour.events"
for mode in "none glyphs" "256 blocks"; do
  set -- $mode
  name="replay ($1, $2)"
  "$rayterm" render "$scene" --size 40x12 --color "$1" --cells "$2" --events "$work/tour.events" \
    --cast "$work/tour.cast" || fail "$name: render --cast failed"
  [ "$("$cast_tool" check "$work/tour.cast")" = "40x12 o=12 i=0 r=0 m=7" ] ||
    fail "$name: unexpected events: $("$cast_tool" check "$work/tour.cast" 2>&1)"
  "$cast_tool" output "$work/tour.cast" >"$work/tour.bytes"
  # The last frame of the text script, colours taken out, as a screen shows its characters.
  "$rayterm" render "$scene" --size 40x12 --color "$1" --cells "$2" --events "$work/tour.events" |
    tail -n 12 | sed 's/\x1b\[[0-9;]*m//g; s/ *$//' >"$work/expected"
  rm -f "$work/done"
  start_cast_pane 40 12 "cat $work/tour.bytes; echo done >$work/done; sleep 30"
  wait_file "$work/done" || fail "$name: the pane did not finish"
  sleep 0.3
  screen >"$work/got"
  cmp -s "$work/got" "$work/expected" || {
    fail "$name: the pane does not show the last frame"
    diff "$work/expected" "$work/got" | head -20
  }
done

# 2. A recorded viewer session: keys, then q. $1: extra option (--record-input or none).
record_session() {
  rm -f "$work/status" "$work/before" "$work/after" "$work/session.cast"
  start_cast_pane 60 20 "stty -g >$work/before; ulimit -f ${2:-unlimited}; trap \"\" XFSZ;
    $rayterm $scene --record $work/session.cast $1 </dev/tty >/dev/tty 2>$work/stderr;
    echo \$? >$work/status; stty -g >$work/after; sleep 30"
}
for input in "" --record-input; do
  name="--record $input"
  record_session "$input"
  wait_for "q quit" || fail "$name: the viewer did not start"
  keys Left x
  sleep 0.5
  keys q
  wait_file "$work/status" || fail "$name: the viewer did not end"
  [ "$(cat "$work/status")" = 0 ] || fail "$name: exit status $(cat "$work/status")"
  summary=$("$cast_tool" check "$work/session.cast") || fail "$name: not valid: $summary"
  case $summary in 60x20\ o=*) ;; *) fail "$name: the header's size: $summary" ;; esac
  want_i="i=0"; [ -n "$input" ] && want_i="i=[1-9]"
  echo "$summary" | grep -q " $want_i" || fail "$name: input events: $summary"
  head -n 1 "$work/session.cast" | grep -qF '"TERM": "screen-256color"' ||
    fail "$name: the header lacks TERM"
done

# 3. A write error mid-session (a 1 KiB file-size limit: the first frame does not fit).
record_session "" 1
wait_file "$work/status" || fail "write error: the viewer did not end"
[ "$(cat "$work/status")" = 1 ] || fail "write error: exit status $(cat "$work/status")"
grep -qF "rayterm: error: cannot write '$work/session.cast': File too large" "$work/stderr" ||
  fail "write error: no clear message ($(cat "$work/stderr"))"
cmp -s "$work/before" "$work/after" || fail "write error: the terminal was not restored"

# 4. A path that cannot be created: the viewer does not start.
rm -f "$work/status"
start_cast_pane 60 20 "$rayterm $scene --record $work/no/dir/x.cast </dev/tty >/dev/tty \
  2>$work/stderr; echo \$? >$work/status; sleep 30"
wait_file "$work/status" || fail "bad --record path: rayterm did not end"
[ "$(cat "$work/status")" = 1 ] || fail "bad --record path: exit status $(cat "$work/status")"
grep -qF "cannot write '$work/no/dir/x.cast'" "$work/stderr" || fail "bad --record path: message"

finish "all recording checks passed"
