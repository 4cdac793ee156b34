#!/usr/bin/env bash
# The line `sketch2face ui --frame-stats` prints is there and well-formed:
# every key, in order, with a number; frame counts that add up; maxima not
# below medians. Timings are not judged here (they depend on the machine).
#   check_frame_stats.sh STDOUT.txt
set -euo pipefail
line=$(grep '^frame-stats: ' "$1" | tail -n 1) || { echo "FAIL: no frame-stats line in $1"; exit 1; }
n='[0-9]+' ms='[0-9]+\.[0-9]{2}'
re="^frame-stats: frames=$n median_ms=$ms p99_ms=$ms max_ms=$ms worst_frame=$n first_frame_ms=$ms startup_frames=$n"
re+=" startup_max_ms=$ms ready_ms=$n busy_frames=$n busy_median_ms=$ms busy_p99_ms=$ms busy_max_ms=$ms"
re+=" ui_median_ms=$ms ui_p99_ms=$ms$"
[[ $line =~ $re ]] || { echo "FAIL: malformed: $line"; exit 1; }
get() { sed -E "s/.* $1=([0-9.]+).*/\1/" <<< "$line"; }
awk -v f="$(get frames)" -v s="$(get startup_frames)" -v b="$(get busy_frames)" -v med="$(get median_ms)" \
    -v p99="$(get p99_ms)" -v max="$(get max_ms)" -v smax="$(get startup_max_ms)" -v bmax="$(get busy_max_ms)" 'BEGIN {
  ok = s >= 1 && s + b <= f && med <= p99 && p99 <= max && smax <= max && bmax <= max
  exit ok ? 0 : 1 }' || { echo "FAIL: inconsistent: $line"; exit 1; }
echo "ok   frame-stats line well-formed: $line"
