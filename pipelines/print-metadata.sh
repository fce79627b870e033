#!/usr/bin/env bash
# The track printed to the terminal, one element message per frame (box, centre, confidence,
# running-time) and one when it is lost, found again or ends; no video output. Usage: print-metadata.sh [--print] IN x,y,w,h
source "$(dirname "$0")/common.sh"
need 2
in="${1:?input video}"; roi="${2:?x,y,w,h of the target}"
if [ "${PRINT_ONLY:-0}" = 1 ]; then
  run_pipeline filesrc location="$in" ! decodebin ! videoconvert ! $(tracker_with roi="$roi" draw=0 post-messages=true) ! fakesink
else
  # The track's messages on stdout; the pipeline's warnings (a refused roi, a setting too
  # slow), which gst-launch prints on stdout, on stderr beside its errors; its exit status.
  gst-launch-1.0 -m filesrc location="$in" ! decodebin ! videoconvert ! \
    $(tracker_with roi="$roi" draw=0 post-messages=true) ! fakesink |
    awk '/track(-lost|-found|-ended)?, timestamp/ { print; fflush(); next }
         /^WARNING: / { print > "/dev/stderr"; fflush("/dev/stderr") }'
  exit "${PIPESTATUS[0]}"
fi
