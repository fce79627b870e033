#!/usr/bin/env bash
# Every face OpenCV's facedetect finds becomes a track (roi-from=face, confirmed after 3
# detections in a row). The Haar cascade misses a face that turns for long stretches, so a
# track goes lost after 3 rounds without a detection but ends only after 300 (about 10 s):
# the face found again keeps its id. Usage: faces.sh [--print] [VIDEO | /dev/videoN]
source "$(dirname "$0")/common.sh"
in="${1:-/dev/video0}"
if [[ "$in" == /dev/video* ]]; then src="v4l2src device=$in"; else src="filesrc location=$in ! decodebin"; fi
run_pipeline $src ! videoconvert ! videoscale ! video/x-raw,width=640,height=480 ! \
  facedetect display=false updates=every_frame ! videoconvert ! \
  $tracker roi-from=face end-rounds=300 max-targets=8 draw=box+ids+trails ! \
  videoconvert ! autovideosink sync=false
