# The set-up the end-to-end scripts share, sourced by each (not run): a work folder removed
# at exit (kept when KEEP is set), the failure count, and panes in tmux servers of their own,
# all killed at exit.
#
#   fail MESSAGE         counts a failure and prints it
#   finish SUMMARY       exits 1 after any failure, else prints SUMMARY and exits 0
#   require_tmux         exits 77 (ctest's skip) when tmux is absent, 1 after a failure
#   start_pane C R CMD   a new tmux server with one pane of C x R cells running CMD;
#                        $E2E_TMUX_CONF is its configuration (default: none, /dev/null)
#   keys ARGS...         tmux send-keys to the pane
#   pane                 the pane's text
#   wait_for TEXT        until the pane shows TEXT (a fixed string), about 10 s at most
#   wait_file FILE       until FILE exists and is not empty, about 10 s at most

work=$(mktemp -d)
failures=0
socket=""
e2e_servers=0

e2e_cleanup() {
  local i
  for ((i = 1; i <= e2e_servers; i++)); do
    tmux -L "rayterm-e2e-$$-$i" kill-server >/dev/null 2>&1
  done
  [ -n "${KEEP:-}" ] || rm -rf "$work"
}
trap e2e_cleanup EXIT

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

finish() {
  if [ "$failures" -gt 0 ]; then
    echo "$failures failure(s)"
    exit 1
  fi
  echo "$1"
  exit 0
}

require_tmux() {
  command -v tmux >/dev/null 2>&1 && return 0
  echo "SKIP: tmux is not installed (apt-get install tmux)"
  exit $((failures > 0 ? 1 : 77))
}

# Each pane gets a server of its own: reusing one socket right after kill-server races with
# the old server's exit ("server exited unexpectedly").
start_pane() {
  [ -n "$socket" ] && tmux -L "$socket" kill-server >/dev/null 2>&1
  e2e_servers=$((e2e_servers + 1))
  socket="rayterm-e2e-$$-$e2e_servers"
  tmux -L "$socket" -f "${E2E_TMUX_CONF:-/dev/null}" new-session -d -s e2e -x "$1" -y "$2" "$3"
}

keys() { tmux -L "$socket" send-keys -t e2e "$@"; }

pane() { tmux -L "$socket" capture-pane -p -t e2e; }

wait_for() {
  for _ in $(seq 1 100); do
    pane 2>/dev/null | grep -qF -- "$1" && return 0
    sleep 0.1
  done
  return 1
}

wait_file() {
  for _ in $(seq 1 100); do
    [ -s "$1" ] && return 0
    sleep 0.1
  done
  return 1
}
