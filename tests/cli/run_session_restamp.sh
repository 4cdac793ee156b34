#!/usr/bin/env bash
# sketch2face session restamp (docs/session_format.md, "Checksums"): a session
# whose checksum was altered checks again after a restamp and is then the
# committed file byte for byte; a malformed file is refused (exit 3) unchanged.
#   run_session_restamp.sh SKETCH2FACE SOURCE_DIR OUT_DIR
set -euo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out" && mkdir -p "$out" && cd "$out"
good="$src/tests/data/sessions/app_initial.json"
sed -E 's/("mesh_hash": *")[0-9a-f]{16}"/\10123456789abcdef"/' "$good" > altered.json
cmp -s altered.json "$good" && { echo "FAIL: the checksum was not altered"; exit 1; }
if "$bin" session check altered.json; then echo "FAIL: an altered checksum checked ok"; exit 1; fi
"$bin" session restamp altered.json
"$bin" session check altered.json
cmp altered.json "$good" || { echo "FAIL: restamp changed more than the checksum"; exit 1; }
echo "ok   restamped: checks ok, the committed file byte for byte"
cp "$src/tests/data/session_malformed.json" malformed.json
set +e
"$bin" session restamp malformed.json
rc=$?
set -e
[ $rc -eq 3 ] || { echo "FAIL: restamp of a malformed file exited $rc, not 3"; exit 1; }
cmp malformed.json "$src/tests/data/session_malformed.json" || { echo "FAIL: the malformed file was changed"; exit 1; }
echo "ok   malformed file refused (exit 2), left as it was"
