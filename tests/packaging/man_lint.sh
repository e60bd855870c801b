#!/usr/bin/env bash
# man_lint.sh PAGE: the manual page without a warning from groff (-ww: all warnings) and
# from mandoc's linter (at warning level; its style notes are not failures). Skipped when
# neither is installed.
set -uo pipefail
page=$1
ran=0 failed=0
if command -v groff >/dev/null; then
  ran=1
  out=$(groff -ww -z -man "$page" 2>&1)
  [[ -z $out ]] || { echo "groff: $out" >&2; failed=1; }
fi
if command -v mandoc >/dev/null; then
  ran=1
  mandoc -Tlint -W warning "$page" || failed=1
fi
((ran)) || { echo "skipped: neither groff nor mandoc is installed"; exit 77; }
exit $failed
