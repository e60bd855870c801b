#!/usr/bin/env bash
# Hostile inputs and write faults, through the rayterm binary: each case's exact stderr and
# exit status (0 ok, 1 an I/O fault, 2 bad input or usage), and for failed writes that no
# partial --out/--image file is left behind. Cases whose device is missing are skipped.
#
# usage: faults.sh RAYTERM
set -u
rayterm=$1
. "$(dirname "$0")/e2e_lib.sh"
cd "$work" || exit 1

# expect NAME STATUS STDERR COMMAND...: runs the command; its status and stderr must match.
expect() {
  local name=$1 status=$2 message=$3
  shift 3
  "$@" >/dev/null 2>"$work/err"
  local got=$?
  [ "$got" = "$status" ] || fail "$name: exit status $got, expected $status"
  [ "$(cat "$work/err")" = "$message" ] || fail "$name: stderr '$(cat "$work/err")'"
}

# ---- Hostile inputs: the caps (README, Scene format, Limits) ----------------------------
most="the most rayterm reads"
# 10^5 nested groups: refused at the 1001st, before the rest is read into nodes.
awk 'BEGIN {
  for (i = 0; i < 100000; i++) print "group"
  for (i = 0; i < 100000; i++) print "end"
}' >deep.scene
expect "nesting" 2 \
  "deep.scene:1001:1: error: group: more than 1000 groups inside one another, $most" \
  "$rayterm" render --size 8x4 deep.scene
# A concave OBJ face (a star) of 4097 corners: refused before ear clipping.
awk -v n=4097 'BEGIN {
  pi = atan2(0, -1)
  for (i = 0; i < n; i++) {
    a = 2 * pi * i / n; r = i % 2 == 0 ? 1 : 0.5
    printf "v %.9f %.9f 0\n", r * cos(a), r * sin(a)
  }
  printf "f"; for (i = 1; i <= n; i++) printf " %d", i; print ""
}' >star.obj
expect "concave face" 2 \
  "star.obj:4098:1: error: a face of 4097 corners that is not convex: more than 4096,"\
" the most rayterm cuts into triangles" \
  "$rayterm" render --size 8x4 star.obj
# A concave face within the cap (4095 corners of the same star) is cut as usual.
head -n 4095 star.obj >star4096.obj
echo "f $(seq -s ' ' 1 4095)" >>star4096.obj
expect "concave face within the cap" 0 "" "$rayterm" render --size 8x4 star4096.obj
if [ -e /dev/zero ]; then
  expect "/dev/zero" 2 \
    "/dev/zero:1:1: error: cannot read file: line 1 is longer than 1 MiB,"\
" the longest line rayterm reads" \
    "$rayterm" render --size 8x4 /dev/zero
fi

# ---- Write faults ----------------------------------------------------------------------
if [ -w /dev/full ]; then
  expect "stdout on /dev/full" 1 \
    "rayterm: error: cannot write to standard output: No space left on device" \
    sh -c "exec \"\$0\" render --size 8x4 >/dev/full" "$rayterm"
  expect "--out /dev/full" 1 \
    "rayterm: error: cannot write '/dev/full': No space left on device" \
    "$rayterm" render --size 8x4 --out /dev/full
  expect "--image /dev/full" 1 \
    "rayterm: error: cannot write '/dev/full': No space left on device" \
    "$rayterm" render --size 8x4 --image /dev/full
  # --stats with stderr on /dev/full: its reason cannot be said, but the status says it, and
  # no frame follows (as after a failed --image).
  sh -c "exec \"\$0\" render --size 8x4 --stats 2>/dev/full" "$rayterm" >stats-frame.txt
  status=$?
  [ "$status" = 1 ] || fail "--stats, stderr on /dev/full: exit status $status, expected 1"
  [ ! -s stats-frame.txt ] || fail "--stats, stderr on /dev/full: a frame was written"
else
  echo "skip: no /dev/full"
fi

# A closed pipe: a frame larger than the pipe's buffer, to a reader that has gone.
"$rayterm" render --size 400x100 --color truecolor 2>"$work/err" | true
status=${PIPESTATUS[0]}
[ "$status" = 1 ] || fail "closed pipe: exit status $status, expected 1"
[ "$(cat "$work/err")" = "rayterm: error: cannot write to standard output: Broken pipe" ] ||
  fail "closed pipe: stderr '$(cat "$work/err")'"

# A full disk, as a file size limit: rayterm ignores SIGXFSZ (the shell here does not), so the
# write fails with EFBIG; the old --out file stays as it was and no temporary is left beside it.
mkdir out && echo old >out/frame.txt
(
  ulimit -f 8
  exec "$rayterm" render --size 400x100 --color truecolor --out out/frame.txt
) 2>"$work/err"
status=$?
[ "$status" = 1 ] || fail "full disk: exit status $status, expected 1"
[ "$(cat "$work/err")" = "rayterm: error: cannot write 'out/frame.txt': File too large" ] ||
  fail "full disk: stderr '$(cat "$work/err")'"
[ "$(cat out/frame.txt)" = old ] || fail "full disk: out/frame.txt was changed"
[ "$(ls out)" = frame.txt ] || fail "full disk: left behind: $(ls out | tr '\n' ' ')"
# And a write that succeeds replaces the file whole, leaving nothing else.
"$rayterm" render --size 8x4 --out out/frame.txt || fail "a good --out failed"
[ "$(ls out)" = frame.txt ] || fail "good --out: left behind: $(ls out | tr '\n' ' ')"
[ "$(cat out/frame.txt)" != old ] || fail "good --out: out/frame.txt not replaced"

# --out through symbolic links, as `>` writes: the link stays and the file it names gets the
# frame (a relative target is read from the link's folder); a dangling link creates its
# target; a loop of links, or a dangling one into a missing folder, is refused.
"$rayterm" render --size 8x4 >expected.txt || fail "render to stdout failed"
mkdir links sub && echo old >sub/target.txt
ln -s ../sub/target.txt links/to-file && ln -s links/to-file to-link
ln -s ../sub/new.txt links/dangling && ln -s self-loop self-loop && ln -s nodir/x.txt to-nodir
for link in links/to-file to-link links/dangling; do
  expect "--out $link" 0 "" "$rayterm" render --size 8x4 --out "$link"
  [ -L "$link" ] || fail "--out $link: the link was replaced"
done
cmp -s sub/target.txt expected.txt || fail "--out through links: sub/target.txt not the frame"
cmp -s sub/new.txt expected.txt || fail "--out links/dangling: sub/new.txt not the frame"
[ "$(ls sub | tr '\n' ' ')" = "new.txt target.txt " ] || fail "links: sub holds $(ls sub)"
[ "$(ls links | tr '\n' ' ')" = "dangling to-file " ] || fail "links: links holds $(ls links)"
expect "--out self-loop" 1 \
  "rayterm: error: cannot write 'self-loop': Too many levels of symbolic links" \
  "$rayterm" render --size 8x4 --out self-loop
[ -L self-loop ] || fail "--out self-loop: the link was replaced"
expect "--out to-nodir" 1 \
  "rayterm: error: cannot write 'to-nodir': No such file or directory" \
  "$rayterm" render --size 8x4 --out to-nodir
[ -L to-nodir ] || fail "--out to-nodir: the link was replaced"
# A link to the file standard output already writes to (/dev/stdout, `>> log`) is written
# through that stream: appended, never replaced by a rename (the log keeps its first line).
if [ -e /proc/self/fd/1 ]; then
  ln -s /proc/self/fd/1 to-stdout && echo "previous line" >log.txt
  "$rayterm" render --size 8x4 --out to-stdout >>log.txt 2>err || fail "--out to-stdout failed"
  { echo "previous line"; cat expected.txt; } >log-expected.txt
  cmp -s log.txt log-expected.txt || fail "--out to-stdout >> log.txt: the log was not appended"
  [ -L to-stdout ] || fail "--out to-stdout: the link was replaced"
fi

# A pipe mesh that may stand in (a mesh and a statement around it) is copied to a temporary
# file; past the file size limit that copy fails with EFBIG before the mesh is asked to stand
# in (a small one is held whole first). It fits the store budget, so it is kept in memory: the
# same frame as without the limit, where rayterm used to die of SIGXFSZ. (One past the budget
# would be refused at its `file` value: scene_budget_test.)
awk 'BEGIN {
  n = 60
  for (i = 0; i <= n; i++) for (j = 0; j <= n; j++) printf "v %d %d 0\n", i, j
  for (i = 0; i < n; i++) for (j = 0; j < n; j++) {
    a = i * (n + 1) + j + 1
    printf "f %d %d %d\nf %d %d %d\n", a, a + n + 1, a + 1, a + 1, a + n + 1, a + n + 2
  }
}' >grid.obj
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >tiny.obj
printf 'mesh file tiny.obj\nmesh file /dev/fd/3\nsphere center 0 0 0 radius 1\n' >piped.scene
"$rayterm" render --size 8x4 piped.scene 3<grid.obj >whole.txt 2>"$work/err" ||
  fail "pipe mesh: the regular-file run failed: $(cat "$work/err")"
(
  ulimit -f 8
  exec "$rayterm" render --size 8x4 piped.scene 3< <(cat grid.obj) >limited.txt
) 2>"$work/err"
status=$?
[ "$status" = 0 ] || fail "pipe mesh under ulimit -f: exit status $status, expected 0"
[ -z "$(cat "$work/err")" ] || fail "pipe mesh under ulimit -f: stderr '$(cat "$work/err")'"
cmp -s whole.txt limited.txt || fail "pipe mesh under ulimit -f: another frame"

finish "ok: every hostile input and fault case"
