#!/usr/bin/env bash
# Live webcam with the swarm drawn over it. Usage: webcam.sh [--print] [x,y,w,h] [device]
source "$(dirname "$0")/common.sh"
roi="${1:-280,200,80,80}"
device="${2:-/dev/video0}"
run_pipeline v4l2src device="$device" ! videoconvert ! videoscale ! video/x-raw,width=640,height=480 ! \
  $(tracker_with roi="$roi" draw=box+ids+centroid+particles+trails) ! videoconvert ! autovideosink sync=false
