#!/usr/bin/env bash
# Every face OpenCV's facedetect finds becomes a track (roi-from=face, confirmed after 3
# detections in a row). The Haar cascade misses a face that turns for long stretches: a
# track goes lost after 3 rounds without a detection, and a face with no other face near it
# ends only after 300 frames (about 10 s), so the face found again keeps its id (the
# defaults; end-rounds=N would make every face's life N rounds). Usage:
# faces.sh [--print] [VIDEO | /dev/videoN]
source "$(dirname "$0")/common.sh"
in="${1:-/dev/video0}"
if [[ "$in" == /dev/video* ]]; then src="v4l2src device=$in"; else src="filesrc location=$in ! decodebin"; fi
run_pipeline $src ! videoconvert ! videoscale ! video/x-raw,width=640,height=480 ! \
  facedetect display=false updates=every_frame ! videoconvert ! \
  $(tracker_with roi-from=face max-targets=8 draw=box+ids+trails) ! \
  videoconvert ! autovideosink sync=false
