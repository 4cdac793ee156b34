#!/usr/bin/env bash
# One window test: replays tests/ui/desktop/recordings/NAME.json in a real
# window (Xvfb, Mesa's software OpenGL), then checks the screenshot, the
# layout file and the saved session (check_window), that the engine's
# headless replay of that session gives the same face (sketch2face session
# check), and that --frame-stats printed its line (check_frame_stats.sh).
# A recording made in the real window (app_*, scripts/record_app_sessions.py)
# names its committed session ("session_file"): the saved one has its checksum.
#   run_window_test.sh NAME SKETCH2FACE CHECK_WINDOW SOURCE_DIR OUT_DIR
set -euo pipefail
name=$1 bin=$2 checker=$3 src=$4 out=$5
rec="$src/tests/ui/desktop/recordings/$name.json"
expect="$src/tests/ui/desktop/recordings/$name.expect.json"
rm -rf "$out" && mkdir -p "$out" && cd "$out"
cp "$src/tests/data/session_malformed.json" bad_session.json
extra=()
if grep -q '"kiosk": true' "$expect"; then extra=(--kiosk --idle-reset 5 --export-dir "$out/exports"); fi
picture=$(sed -n 's/^ *"reference": "\([^"]*\)".*/\1/p' "$expect")
if [ -n "$picture" ]; then extra+=(--reference "$src/$picture"); fi
export LIBGL_ALWAYS_SOFTWARE=1
xvfb-run -a -s "-screen 0 1600x900x24" "$bin" ui --replay "$rec" --screenshot "$name.png" --layout "$name.layout.json" \
  --save-session "$name.session.json" --export "$name.obj" --frame-stats --timeout 600 "${extra[@]}" | tee stdout.txt
bash "$src/tests/ui/desktop/window/check_frame_stats.sh" stdout.txt
"$checker" "$expect" "$name.layout.json" "$name.png" "$name.session.json" --dir "$out" --export-dir "$out/exports" \
  --stdout stdout.txt
"$bin" session check "$name.session.json"
committed=$(sed -n 's/^ *"session_file": "\([^"]*\)".*/\1/p' "$expect")
if [ -n "$committed" ]; then
  hash_of() { sed -n 's/.*"mesh_hash": *"\([0-9a-f]\{16\}\)".*/\1/p' "$1" | tail -n 1; }
  want=$(hash_of "$src/$committed") got=$(hash_of "$name.session.json")
  [ -n "$want" ] && [ "$want" = "$got" ] || { echo "FAIL: saved session's checksum $got is not $committed's ($want)"; exit 1; }
  echo "ok   saved session's checksum is $committed's ($want)"
fi
