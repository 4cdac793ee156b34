#!/usr/bin/env bash
# --json echoes paths as they were given: one holding a quote and a backslash
# (and one that is not UTF-8) still gives one valid JSON object, and the path
# reads back as given. Also: infer --json reports the fit's placement read.
#   run_json_paths.sh SKETCH2FACE SOURCE_DIR OUT_DIR
set -euo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out" && mkdir -p "$out/with\"quote\\back" && cd "$out"
# The JSON on stdin parses to one object whose KEY is VALUE.
check() {
  python3 -c '
import json, os, sys
text = sys.stdin.buffer.read()
try:
    j = json.loads(text.decode("utf-8"))
except ValueError as e:
    sys.exit("FAIL: not JSON (%s): %r" % (e, text[:200]))
key, want = sys.argv[1], os.fsencode(sys.argv[2]).decode("utf-8")
if j.get(key) != want: sys.exit("FAIL: %s is %r, not %r" % (key, j.get(key), want))
' "$1" "$2"
}
mesh="$out/with\"quote\\back/face \"1\"\\.obj"
"$bin" infer "$src/docs/freehand/smile.png" -o "$mesh" --json > infer.json
[ -s "$mesh" ] || { echo "FAIL: infer wrote no $mesh"; exit 1; }
check out "$mesh" < infer.json
echo "ok   infer -o with a quote and a backslash: valid JSON, the path as given"
# The fit's report carries the placement read: six finite figures, the scale near 1.
python3 -c '
import json, math, sys
p = json.load(open(sys.argv[1]))["fit"]["placement_read"]
vals = p["shift_px"] + [p[k] for k in ("scale", "roll_deg", "yaw_deg", "pitch_deg")]
if len(vals) != 6 or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
    sys.exit("FAIL: placement_read %r" % p)
if not 0.8 < p["scale"] < 1.25: sys.exit("FAIL: placement_read scale %r" % p["scale"])
' infer.json
echo "ok   infer --json reports the placement read"
session="$out/with\"quote\\back/session\\\"x\".json"
cp "$src/tests/data/sessions/initial.json" "$session"
"$bin" session check "$session" --json > check.json
check file "$session" < check.json
check checksum ok < check.json
"$bin" session restamp "$session" --json > restamp.json
check file "$session" < restamp.json
echo "ok   session check and restamp of such a file: valid JSON, the path as given"
# Not UTF-8: the byte becomes U+FFFD, the output stays JSON.
odd=$(printf 'odd\xffname.json')
cp "$src/tests/data/sessions/initial.json" "$odd"
"$bin" session check "$odd" --json > odd.json
check file "odd"$'\xef\xbf\xbd'"name.json" < odd.json
echo "ok   a path that is not UTF-8: valid JSON, the odd byte replaced"
