#!/usr/bin/env bash
# The main job on its generated clip: it renders, writes the track, and keeps the target.
set -euo pipefail
render="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$render" --quiet --frames 120 --output "$dir/r.webm" --track "$dir/t.json" > "$dir/log"
cat "$dir/log"
[ -s "$dir/r.webm" ] || { echo "no render"; exit 1; }
grep -q '"track_id": 1' "$dir/t.json" || { echo "no track in the JSON"; exit 1; }
[ "$(grep -c '"frame"' "$dir/t.json")" = 120 ] || { echo "not one row per frame"; exit 1; }
pct=$(sed -n 's/.*(\([0-9.]*\)%).*/\1/p' "$dir/log")
awk -v p="$pct" 'BEGIN { exit !(p >= 95) }' || { echo "centre inside on only $pct%"; exit 1; }
"$render" --quiet --frames 30 --output "$dir/r2.webm" --track "$dir/t.csv" > /dev/null
[ "$(wc -l < "$dir/t.csv")" = 31 ] || { echo "CSV rows"; exit 1; }
echo "ok"
