#!/usr/bin/env bash
# The window with no model folder: it opens, says why in the window (the
# layout file carries the message, the screenshot shows it), exits 1, no crash.
#   run_missing_model.sh SKETCH2FACE SOURCE_DIR OUT_DIR
set -uo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out" && mkdir -p "$out" && cd "$out" || exit 1
LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s "-screen 0 1600x900x24" "$bin" ui --model "$out/no_such_model" \
  --replay "$src/tests/ui/desktop/recordings/initial.json" --screenshot shot.png --layout layout.json --timeout 120 2> stderr.txt
rc=$?
cat stderr.txt
[ "$rc" -eq 1 ] || { echo "FAIL: exit $rc, expected 1"; exit 1; }
grep -q "the face engine did not load" stderr.txt || { echo "FAIL: no message on stderr"; exit 1; }
grep -q '"load_error": "..*no_such_model' layout.json || { echo "FAIL: the window shows no load error"; exit 1; }
[ -s shot.png ] || { echo "FAIL: no screenshot"; exit 1; }
echo "ok: missing model folder reported in the window"
