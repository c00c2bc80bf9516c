#!/usr/bin/env bash
# Fails (exit 1) when clang-format-14 would change any tracked C++ file under include/ src/ apps/
# tests/ bench/ examples/ fuzz/, listing those files; exit 0 when all are formatted (.clang-format).
# Usage: scripts/check_format.sh          check (what scripts/test.sh runs first)
#        scripts/check_format.sh --fix    reformat the listed files in place
#        scripts/check_format.sh --diff   print the changes clang-format would make
# clang-format-14 exactly: other versions format some constructs differently. CLANG_FORMAT=...
# overrides the binary (at your own risk).
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format-14}
mode=${1:-check}
case "$mode" in check|--fix|--diff) ;; *) echo "usage: $0 [--fix|--diff]" >&2; exit 2 ;; esac
if ! command -v "$CLANG_FORMAT" >/dev/null 2>&1; then
  echo "check_format: $CLANG_FORMAT not found (bash scripts/setup.sh installs it)" >&2
  exit 2
fi

mapfile -t files < <(git ls-files -- 'include/*.cpp' 'include/*.hpp' 'src/*.cpp' 'src/*.hpp' \
  'apps/*.cpp' 'apps/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'bench/*.cpp' 'bench/*.hpp' \
  'examples/*.cpp' 'examples/*.hpp' 'fuzz/*.cpp' 'fuzz/*.hpp')
# A tracked file deleted in the working tree is not checked.
existing=()
for f in "${files[@]}"; do [ -f "$f" ] && existing+=("$f"); done

# One clang-format per file, in parallel; print the names of the files it would change.
mapfile -t bad < <(printf '%s\0' "${existing[@]}" | xargs -0 -r -n 1 -P "$(nproc)" sh -c \
  '"$0" --dry-run -Werror --style=file "$1" >/dev/null 2>&1 || echo "$1"' "$CLANG_FORMAT" | sort)

if [ ${#bad[@]} -eq 0 ]; then
  echo "check_format: ${#existing[@]} files formatted"
  exit 0
fi
case "$mode" in
  --fix)
    "$CLANG_FORMAT" -i --style=file "${bad[@]}"
    echo "check_format: reformatted ${#bad[@]} files:"; printf '  %s\n' "${bad[@]}"
    exit 0 ;;
  --diff)
    for f in "${bad[@]}"; do "$CLANG_FORMAT" --style=file "$f" | diff -u --label "$f" --label "$f (formatted)" "$f" - || true; done ;;
esac
echo "check_format: ${#bad[@]} of ${#existing[@]} files need clang-format-14 (scripts/check_format.sh --fix):" >&2
printf '  %s\n' "${bad[@]}" >&2
exit 1
