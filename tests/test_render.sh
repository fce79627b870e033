#!/usr/bin/env bash
# The main job on its generated clip: it renders, writes the track, and keeps the target.
# With scripts/main-job as the second argument: called from another folder it reads and
# writes there, and it refuses a malformed --roi or a run that tracks nothing.
set -euo pipefail
render="$1"
main_job="${2:-}"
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
if [ -n "$main_job" ]; then
  mkdir "$dir/elsewhere"
  cd "$dir/elsewhere"
  export SWARMTRACK_NO_SETUP=1
  "$main_job" --quiet --input ../r2.webm --roi 60,40,30,30 > log 2>&1 || { cat log; echo "main-job from another folder"; exit 1; }
  [ -s out/render.webm ] && [ -s out/track.csv ] || { echo "out/ is not in the calling folder"; exit 1; }
  status=0; "$main_job" --quiet --input ../r2.webm --roi abc > log 2>&1 || status=$?
  [ "$status" = 2 ] && grep -q 'roi "abc": it has 1 value, not 4' log || { cat log; echo "malformed --roi: status $status"; exit 1; }
  status=0; "$main_job" --quiet --input ../r2.webm --roi 900,900,10,10 > log 2>&1 || status=$?
  [ "$status" = 3 ] && grep -q "nothing was tracked" log || { cat log; echo "nothing tracked: status $status"; exit 1; }
fi
echo "ok"
