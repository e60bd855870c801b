#!/usr/bin/env bash
# completion_bash.sh COMPLETION (run as bash --norc): the script loads without error, and
# _rayterm, called as bash calls it for <TAB>, offers the expected words. File names are
# completed in a folder of its own, so adding a scene to scenes/ changes nothing here.
set -uo pipefail
# shellcheck source=/dev/null
source "$1" || { echo "the completion script does not load" >&2; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir" || exit 1
mkdir models
touch cone.scene snowman.scene sphere.scene bunny.obj part.STL scan.ply balls.nff notes.txt
failed=0

complete_line() { # WORDS...: the cursor on the last word; prints COMPREPLY sorted
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  _rayterm rayterm "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]}"
  ((${#COMPREPLY[@]} == 0)) || printf '%s\n' "${COMPREPLY[@]}" | LC_ALL=C sort | tr '\n' ' '
}

expect() { # WANT WORDS...
  local want=$1 got
  shift
  got=$(complete_line "$@")
  if [[ $got != "$want" ]]; then
    echo "rayterm $* <TAB>: got '$got', want '$want'" >&2
    failed=1
  fi
}

expect '16 256 auto none truecolor ' rayterm render --color ''
expect 'truecolor ' rayterm render --color t
expect 'blocks ' rayterm --cells b
expect 'balanced best ' rayterm --quality b
first='balls.nff bench bunny.obj cone.scene explain models part.STL render scan.ply '
first+='snowman.scene sphere.scene stats trace '
expect "$first" rayterm ''
expect 'render ' rayterm ren
expect '--ray --rays ' rayterm trace --ray
expect 'scan.ply snowman.scene sphere.scene ' rayterm render s
expect '--json ' rayterm stats --j
expect 'models ' rayterm render mo
expect '' rayterm trace x.scene --ray 1 2 3 4 ''
expect 'frames ' rayterm bench fr
exit $failed
