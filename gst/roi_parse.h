// Parsing of the `roi` property: "x,y,w,h" in pixels.
#pragma once

#include <opencv2/core.hpp>

namespace swarmtrack {

// Reads "x,y,w,h" (numbers, optional spaces, locale-independent) with w, h > 0.
// Returns false, leaving *box untouched, on anything else.
bool parseRoi(const char* text, cv::Rect2d* box);

}  // namespace swarmtrack
