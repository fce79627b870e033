#!/usr/bin/env bash
# A video file rendered to an annotated WebM. Usage: render-file.sh [--print] IN OUT x,y,w,h
source "$(dirname "$0")/common.sh"
need 3
in="${1:?input video}"; out="${2:?output .webm}"; roi="${3:?x,y,w,h of the target}"
run_pipeline filesrc location="$in" ! decodebin ! videoconvert ! \
  $(tracker_with roi="$roi" draw=box+ids+centroid+particles+trails) ! videoconvert ! \
  vp8enc deadline=1 ! webmmux ! filesink location="$out"
