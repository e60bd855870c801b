#!/bin/sh
# Runs every key capability of the common terminals' terminfo entries through the decoder:
# `infocmp -1 -x` prints each entry, one capability a line; terminfo_keys_check (its first
# argument) decodes them. Skipped (exit 77) when infocmp or the entries are missing; Debian
# has them in ncurses-bin and ncurses-term.
checker=$1
terminals="xterm xterm-256color tmux tmux-256color screen screen-256color rxvt rxvt-unicode
  linux putty konsole iterm2 mintty st alacritty mlterm vte-256color"

if ! command -v infocmp >/dev/null 2>&1; then
  echo "skipped: infocmp is not installed (apt-get install ncurses-bin ncurses-term)"
  exit 77
fi
lines=$(for t in $terminals; do
  if ! infocmp -1 -x "$t" >/dev/null 2>&1; then
    echo "missing: no terminfo entry for $t (apt-get install ncurses-term)" >&2
    continue
  fi
  infocmp -1 -x "$t" | sed -n "s/^[[:space:]]*\(k[A-Za-z0-9]*\)=\(.*\),\$/$t	\1	\2/p"
done)
if [ -z "$lines" ]; then
  echo "skipped: none of the terminals has a terminfo entry here"
  exit 77
fi
printf '%s\n' "$lines" | "$checker"
