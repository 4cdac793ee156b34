#!/usr/bin/env bash
# Runs every row of tests/cli/bad_inputs.tsv against the sketch2face binary:
# the exit code must be the row's, the output (stdout + stderr) must match its
# message, the "then" condition must hold afterwards, and nothing may run
# longer than 60 s (a hang) or print a sanitizer report. Also checks that
# docs/reliability.md lists every row with the same exit code.
#   run_bad_inputs.sh SKETCH2FACE_BINARY SOURCE_DIR [--markdown]
# --markdown prints the docs table (row, exit code, first line of the message).
set -u
S2F=$(cd "$(dirname "${1:?sketch2face binary}")" && pwd)/$(basename "$1")
SRC=$(cd "${2:?source dir}" && pwd)
markdown=${3:-}
D="$SRC/tests/cli/data"
table="$SRC/tests/cli/bad_inputs.tsv"
doc="$SRC/docs/reliability.md"
work=$(mktemp -d)
trap 'chmod -R u+w "$work"; rm -rf "$work"' EXIT
export S2F D SRC
bad=0 n=0
# A build without the desktop app (S2F_GUI=OFF, e.g. the sanitizer build)
# skips the rows of `sketch2face ui`.
gui=1
"$S2F" ui --size 10x10 2>&1 | grep -q "has no desktop app" && gui=0
[ -n "$markdown" ] && { echo "| input | exit | message |"; echo "| --- | --- | --- |"; }
while IFS=$'\t' read -r name code regex cmd after; do
  case "$name" in '#'*|'') continue ;; esac
  case "$name" in ui:*) [ "$gui" = 0 ] && { echo "skip: $name (no desktop app in this build)"; continue; } ;; esac
  n=$((n + 1))
  T="$work/$n"
  mkdir -p "$T"
  export T
  out=$(cd "$T" && timeout 60 bash -c "$cmd" 2>&1)
  rc=$?
  first=$(printf '%s\n' "$out" | grep -av '^\s*$' | tail -n 1)
  if [ -n "$markdown" ]; then
    shown=$(printf '%s' "$first" | sed "s|$work/$n|T|g; s|$SRC|.|g; s/|/\\\\|/g")
    if [ -z "$shown" ]; then echo "| $name | $rc | (no output) |"; else echo "| $name | $rc | \`\` $shown \`\` |"; fi
    continue
  fi
  why=""
  [ "$rc" = "$code" ] || why="exit $rc, expected $code"
  if [ "$regex" != ".*" ] && ! printf '%s\n' "$out" | grep -aEq -- "$regex"; then why="$why; output does not match /$regex/"; fi
  if printf '%s\n' "$out" | grep -aEq 'runtime error|Sanitizer|terminate called'; then why="$why; sanitizer or abort report"; fi
  if [ -n "$after" ] && ! (cd "$T" && T="$T" bash -c "$after"); then why="$why; afterwards '$after' is false"; fi
  if [ -f "$doc" ] && ! grep -Fq "| $name | $code |" "$doc"; then why="$why; docs/reliability.md has no row '| $name | $code |'"; fi
  if [ -n "$why" ]; then
    bad=$((bad + 1))
    echo "FAIL: $name: $why"
    echo "  command: $cmd"
    printf '%s\n' "$out" | tail -n 5 | sed 's/^/  | /'
  else
    echo "ok:   $name (exit $rc)"
  fi
done < "$table"
[ -n "$markdown" ] && exit 0
echo "$((n - bad)) of $n bad inputs handled as documented"
[ "$bad" -eq 0 ]
