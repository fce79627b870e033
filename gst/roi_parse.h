// Parsing of the `roi` property: "x,y,w,h" in pixels, several separated by ";".
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace swarmtrack {

// What keeps a box from being a target (a coordinate not finite or beyond 1e7 pixels, a
// width or height not positive), or "" when it can be one.
std::string boxProblem(double x, double y, double w, double h);

// Reads "x,y,w,h" (numbers, optional spaces, locale-independent) with w, h > 0.
// Returns false, leaving *box untouched, on anything else; `why` then says what is wrong.
bool parseRoi(const char* text, cv::Rect2d* box, std::string* why = nullptr);

// Reads one or more boxes separated by ";" (each as parseRoi). Returns false, leaving *boxes
// untouched, if any is malformed; `why` then names the box and what is wrong with it.
bool parseRois(const char* text, std::vector<cv::Rect2d>* boxes, std::string* why = nullptr);

}  // namespace swarmtrack
