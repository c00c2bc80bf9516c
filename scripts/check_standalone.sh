#!/usr/bin/env bash
# The repository stands alone: a user clones it without the workplace's shared folder beside it,
# so no file of the repository may point there (a relative path up into a sibling `shared`
# folder, or the workplace's absolute path to it). Scenes and captures the tests need live in
# data/ (docs/design.md, "Quality bars").
# Usage: scripts/check_standalone.sh [ROOT]   (default: this repository)
# Lists each offending line as FILE:LINE:TEXT; exit 1 when there is one, 0 when none, 2 when
# ROOT is not a folder.
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
[ -d "$root" ] || { echo "check_standalone: $root is not a folder" >&2; exit 2; }
cd "$root"
# The pattern is built from parts so that this script does not name what it looks for.
up='\.\.'
workplace='/work'
pattern="(${up}/shared([/\"'\` ]|$))|(${workplace}/shared)"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  # Tracked files and new files not ignored (a build folder's copies do not count).
  list() { git ls-files -z --cached --others --exclude-standard; }
else
  list() { find . -path ./.git -prune -o -type f -print0; }
fi
hits=$(list | xargs -0 -r grep -a -H -n -E "$pattern" -- 2>/dev/null | cut -c1-200 || true)
if [ -n "$hits" ]; then
  printf '%s\n' "$hits"
  echo "check_standalone: $(printf '%s\n' "$hits" | wc -l) line(s) point outside the repository;" \
       "copy what they need into data/ and point there" >&2
  exit 1
fi
echo "check_standalone: no file points outside the repository"
