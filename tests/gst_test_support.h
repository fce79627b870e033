// Helpers for the element tests: frames in any format from a BGR image, and metadata reading.
#pragma once

#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <string>

#include "gst/swarmtrack/particlemeta.h"

namespace swarmtrack::test {

// Registers the elements (statically linked) once per test binary.
void registerElements();

// Video info for a format; with `padded`, strides are aligned to 64 bytes past the row.
GstVideoInfo makeInfo(GstVideoFormat format, int width, int height, bool padded);

// A buffer in `info`'s layout (with a GstVideoMeta carrying its strides) holding `bgr`.
GstBuffer* makeBuffer(const cv::Mat& bgr, const GstVideoInfo& info, GstClockTime pts);

// The buffer's picture back as BGR.
cv::Mat toBgr(GstBuffer* buffer, const GstVideoInfo& info);

std::string capsString(const GstVideoInfo& info);

GstVideoRegionOfInterestMeta* roiMeta(GstBuffer* buffer);
double roiParam(GstVideoRegionOfInterestMeta* meta, const char* field);

}  // namespace swarmtrack::test
