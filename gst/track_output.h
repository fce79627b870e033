// What a track leaves on the stream: its metadata on the buffer (a ROI meta with the
// `tracking` params, and the particle meta) and its element messages on the bus.
#pragma once

#include <gst/base/gstbasetransform.h>
#include <gst/video/video.h>

#include "track_set.h"

namespace swarmtrack {

// Attaches the track's ROI meta (type `element_name`, id = track id) and particle meta.
void attachTrackMeta(GstBuffer* buf, const char* element_name, const Track& track,
                     cv::Size frame);

// Posts the track as an element message named `element_name`, or "<element_name>-<event>"
// ("lost", "found", "ended"); an ended message also carries `reason`.
void postTrack(GstBaseTransform* trans, GstBuffer* buf, const char* element_name,
               const Track& track, const char* event, const char* reason = nullptr);

// The upstream ROI metas of roi_type `type` on `buf`, clipped to the frame (those with no
// pixel in it are left out), into `out`.
void readDetections(GstBuffer* buf, GQuark type, cv::Size frame, std::vector<Detection>& out);

}  // namespace swarmtrack
