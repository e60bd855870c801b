#!/usr/bin/env bash
# completion_zsh.sh COMPLETION: the zsh completion parses (zsh -n). Skipped without zsh.
set -uo pipefail
command -v zsh >/dev/null || { echo "skipped: zsh is not installed"; exit 77; }
zsh -n "$1"
