#!/usr/bin/env bash
# The main job on its generated clip: it renders, writes the track, and keeps the target.
# With scripts/main-job as the second argument: called from another folder it reads and
# writes there, and it refuses a malformed --roi or a run that tracks nothing.
set -euo pipefail
render="$1"
main_job="${2:-}"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$render" --frames 120 --output "$dir/r.webm" --track "$dir/t.json" > "$dir/log" 2> /dev/null
cat "$dir/log"
[ -s "$dir/r.webm" ] || { echo "no render"; exit 1; }
grep -q '"track_id": 1' "$dir/t.json" || { echo "no track in the JSON"; exit 1; }
[ "$(grep -c '"frame"' "$dir/t.json")" = 120 ] || { echo "not one row per frame"; exit 1; }
pct=$(sed -n 's/.*(\([0-9.]*\)%).*/\1/p' "$dir/log")
awk -v p="$pct" 'BEGIN { exit !(p >= 95) }' || { echo "centre inside on only $pct%"; exit 1; }
"$render" --quiet --frames 30 --output "$dir/r2.webm" --track "$dir/t.csv" > "$dir/quiet" 2>&1
[ "$(wc -l < "$dir/t.csv")" = 31 ] || { echo "CSV rows"; exit 1; }
[ ! -s "$dir/quiet" ] || { cat "$dir/quiet"; echo "--quiet printed"; exit 1; }
# MOTChallenge's result format: frame,id,x,y,w,h,conf,-1,-1,-1 from frame 1, one row a frame.
"$render" --quiet --frames 10 --output "$dir/r4.webm" --track "$dir/t4.txt"
[ "$(wc -l < "$dir/t4.txt")" = 10 ] && head -1 "$dir/t4.txt" | grep -qE '^1,1,[0-9.]+,[0-9.]+,64,64,[0-9.]+,-1,-1,-1$' ||
  { head -3 "$dir/t4.txt"; echo "MOTChallenge rows"; exit 1; }
"$render" --quiet --frames 10 --output "$dir/r3.mkv" --track "$dir/t3.csv" --bitrate 500
[ -s "$dir/r3.mkv" ] || { echo "no Matroska render"; exit 1; }
# Wrong arguments: exit 2, saying which.
refused() {
  local want="$1"; shift
  status=0; "$render" --frames 5 --output "$dir/bad.webm" --track "$dir/bad.csv" "$@" > "$dir/log" 2>&1 || status=$?
  [ "$status" = 2 ] && grep -q -- "$want" "$dir/log" || { cat "$dir/log"; echo "$*: status $status"; exit 1; }
}
refused "give a number of frames" --frames -5
refused "give kbit/s" --bitrate 0
refused "container follows the output's extension" --output "$dir/x.avi"
refused "property particles: 999999 is out of its range" --tracker "swarmtrack particles=999999"
refused 'no property "nosuch"' --tracker "swarmtrack nosuch=1"
refused "template-size must be odd" --tracker "ragdolltrack template-size=10"
refused "does not go in WebM" --codec h264
refused "expected vp8, vp9 or h264" --codec vp7
refused "identity is not a tracker" --tracker identity
refused "no such file or folder" --input "$dir/nonexistent.webm"
# The generated clip takes the user's --roi: a box outside it tracks nothing (exit 3).
status=0; "$render" --frames 5 --output "$dir/o.webm" --track "$dir/o.csv" --roi 900,900,10,10 > "$dir/log" 2>&1 || status=$?
[ "$status" = 3 ] && grep -q "nothing was tracked" "$dir/log" || { cat "$dir/log"; echo "--roi on the generated clip: status $status"; exit 1; }
if ! gst-inspect-1.0 x264enc > /dev/null 2>&1; then
  refused "gstreamer1.0-plugins-ugly" --output "$dir/x.mp4"
fi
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
