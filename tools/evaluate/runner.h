// Runs one tracker over one sequence and collects what it reported on every frame, with the
// time it spent (inside the element, so decoding is left out).
#pragma once

#include <string>
#include <vector>

#include <gst/gst.h>

#include "dataset.h"
#include "metrics.h"

namespace swarmtrack::eval {

struct Run {
  std::vector<Report> reports;  // one per frame
  double ms_per_frame = 0.0;
  bool ok = false;
  std::string error;
};

// What the tracker is fed: gray frames (every frame converted to GRAY8 and back first, a camera
// without colour) and the raw format it gets (I420 as from cameras and decoders, the default;
// RGB as many applications give; empty, from code only: whatever the tracker negotiates). A
// tracker that cannot take the format gets the same frames converted by videoconvert.
struct Input {
  bool gray = false;
  std::string format = "I420";
};

// `tracker` is a GStreamer element line (its initial box is filled in: `roi` for the swarmtrack
// elements, `object-initial-*` for cvtracker) or `camshift` (the OpenCV baseline, run on the
// decoded frames). A sequence scaled by scaledBy() is upscaled as it plays.
Run runTracker(const Sequence& seq, const std::string& tracker, const Input& input = {});

// What a tracker reported on `buf`: its first ROI meta's box (and the `tracking` params'
// centre, lost flag and confidence, and a ragdoll's furthest particle as its size).
Report reportOf(GstBuffer* buf);

// Buffer probes on the sink and src pads of the element named "tracker" in `pipeline`, both
// given `data`; the element's factory name.
std::string probeTracker(GstElement* pipeline, GstPadProbeCallback on_sink,
                         GstPadProbeCallback on_src, gpointer data);

// Plays `pipeline` to its end and back to NULL; false, with the error's text in `error`, if
// it stopped on an error.
bool playToEnd(GstElement* pipeline, std::string* error);

// The element line with its initial box set: `roi` for the swarmtrack elements,
// `object-initial-*` for cvtracker (drawing off), unchanged for elements that track nothing.
std::string withInitialBox(const std::string& tracker, const cv::Rect2d& box);

// `s` as a JSON string, quoted and escaped.
std::string jsonString(const std::string& s);

}  // namespace swarmtrack::eval
