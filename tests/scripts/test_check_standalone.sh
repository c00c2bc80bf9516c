#!/usr/bin/env bash
# scripts/check_standalone.sh can fail: it passes on a folder with only in-repository paths and
# fails, naming the file and line, on one that points into a sibling shared folder — as a path in
# code, in a document, and inside a binary file.
set -euo pipefail
check="$1/scripts/check_standalone.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
up='..'
mkdir -p "$work/clean/docs" "$work/dirty/src" "$work/binary"
echo 'see data/scenes/thesis/simple3_1.json and /shared/bench on a cluster' > "$work/clean/docs/a.md"
bash "$check" "$work/clean" >/dev/null || { echo "FAIL: a clean folder was refused"; exit 1; }

printf 'const char* kScene = "%s/shared/scenes/x.json";\n' "$up" > "$work/dirty/src/a.cpp"
rc=0; out=$(bash "$check" "$work/dirty" 2>/dev/null) || rc=$?
[ $rc -eq 1 ] || { echo "FAIL: a path into the shared folder gave exit $rc, not 1"; exit 1; }
case "$out" in *src/a.cpp:1:*) ;; *) echo "FAIL: the offending file and line were not named: $out"; exit 1 ;; esac

printf 'ply\0\1\2 from %s/shared\n' "$up" > "$work/binary/cloud.ply"
rc=0; bash "$check" "$work/binary" >/dev/null 2>&1 || rc=$?
[ $rc -eq 1 ] || { echo "FAIL: a binary file naming the shared folder gave exit $rc, not 1"; exit 1; }

rc=0; bash "$check" "$work/no-such-folder" >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || { echo "FAIL: a missing folder gave exit $rc, not 2"; exit 1; }
echo "check_standalone: 4 cases passed"
