#!/usr/bin/env bash
# The Python example reads both metas of every buffer through PyGObject (the particle meta by
# the project's typelib) downstream of videoconvert and videoscale, and follows the ball.
set -euo pipefail
python="$1"
script="$2"
out=$("$python" "$script" --frames 61)
lines=$(grep -c '^pts=.* track=1 .* particles=[1-9]' <<<"$out")
[ "$lines" -eq 61 ] || { echo "expected 61 tracked buffers, got $lines"; echo "$out" | tail; exit 1; }
# videotestsrc's ball is at (293, 166) of 320x240 on frame 60: (586, 332) at 640x480.
last=$(tail -1 <<<"$out" | sed -E 's/.*centre=([0-9.]+),([0-9.]+).*/\1 \2/')
read -r x y <<<"$last"
awk -v x="$x" -v y="$y" 'BEGIN { d = sqrt((x - 586) ^ 2 + (y - 332) ^ 2); if (d > 40) { print "centre " x "," y " is " d " px from the ball"; exit 1 } }'
echo "ok: $lines buffers, last centre $x,$y"
