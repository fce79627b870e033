#!/usr/bin/env bash
# Draw the target with the mouse: press, drag and release in the video window (GstNavigation);
# drag again to pick another. Usage: select-with-mouse.sh [--print] [VIDEO | /dev/videoN]
source "$(dirname "$0")/common.sh"
in="${1:-/dev/video0}"
if [[ "$in" == /dev/video* ]]; then src="v4l2src device=$in"; else src="filesrc location=$in ! decodebin"; fi
run_pipeline $src ! videoconvert ! videoscale ! video/x-raw,width=640,height=480 ! \
  $(tracker_with mouse-select=true draw=box+ids+centroid+particles) ! videoconvert ! autovideosink sync=false
