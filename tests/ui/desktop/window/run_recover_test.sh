#!/usr/bin/env bash
# The recovery offer after a session that was not closed (Xvfb, Mesa's
# software OpenGL, like run_window_test.sh):
#   1. recover_draw.json draws four strokes with --autosave; once the replay
#      has ended (--hold keeps the window open) the app is killed (SIGKILL).
#   2. The next start offers the autosave; recover_accept.json presses Enter.
#      The session it shows and saves is the one drawn: check_window against
#      recover_accept.expect.json (the recorded strokes, exactly), the
#      autosave's checksum, and `sketch2face session check`.
#   3. With the killed run's autosave back in place, recover_decline.json
#      presses N: a blank canvas, no operations, and the autosave file removed.
#   run_recover_test.sh SKETCH2FACE CHECK_WINDOW SOURCE_DIR OUT_DIR
set -euo pipefail
bin=$1 checker=$2 src=$3 out=$4
recs="$src/tests/ui/desktop/recordings"
rm -rf "$out" && mkdir -p "$out/state" && cd "$out"
autosave="$out/state/autosave.json"
export LIBGL_ALWAYS_SOFTWARE=1
xvfb=(xvfb-run -a -s "-screen 0 1600x900x24")
fail() { echo "FAIL: $*"; exit 1; }
hash_of() { grep -o '"mesh_hash": *"[0-9a-f]*"' "$1" | grep -o '[0-9a-f]\{16\}'; }

# 1. Draw, then die without closing.
"${xvfb[@]}" sh -c 'echo $$ > app.pid; exec "$0" "$@"' "$bin" ui --replay "$recs/recover_draw.json" --hold \
  --autosave "$autosave" --frame-stats > draw.log 2>&1 &
runner=$!
for _ in $(seq 1 1200); do
  grep -q "the replay ended" draw.log && break
  kill -0 "$runner" 2> /dev/null || { cat draw.log; fail "the drawing run ended by itself"; }
  sleep 0.5
done
grep -q "the replay ended" draw.log || { cat draw.log; fail "the drawing run did not finish its replay"; }
kill -KILL "$(cat app.pid)"
wait "$runner" || true
cat draw.log
[ -s "$autosave" ] || fail "no autosave file after the killed run"
[ "$(grep -c '"op":' "$autosave")" -eq 4 ] || fail "the autosave does not hold the four strokes"
cp "$autosave" killed_autosave.json
echo "ok   killed after the replay; the autosave holds 4 operations, checksum $(hash_of killed_autosave.json)"

# 2. Accept the offer.
"${xvfb[@]}" "$bin" ui --replay "$recs/recover_accept.json" --autosave "$autosave" --screenshot recover_accept.png \
  --layout recover_accept.layout.json --save-session recover_accept.session.json --frame-stats --timeout 600 |
  tee accept.log
bash "$src/tests/ui/desktop/window/check_frame_stats.sh" accept.log
"$checker" "$recs/recover_accept.expect.json" recover_accept.layout.json recover_accept.png recover_accept.session.json
[ "$(hash_of recover_accept.session.json)" = "$(hash_of killed_autosave.json)" ] ||
  fail "the recovered face's checksum differs from the killed session's"
echo "ok   the recovered session's checksum is the killed session's"
"$bin" session check recover_accept.session.json

# 3. Decline it.
cp killed_autosave.json "$autosave"
"${xvfb[@]}" "$bin" ui --replay "$recs/recover_decline.json" --autosave "$autosave" --screenshot recover_decline.png \
  --layout recover_decline.layout.json --save-session recover_decline.session.json --frame-stats --timeout 600
"$checker" "$recs/recover_decline.expect.json" recover_decline.layout.json recover_decline.png recover_decline.session.json
[ ! -e "$autosave" ] || fail "declining left the autosave file in place"
echo "ok   declined: a blank canvas and the autosave file removed"
echo "recovery: all checks hold"
