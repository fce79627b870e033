// libFuzzer target: the `roi` property parser (one box, or several separated by ";") on
// arbitrary text.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "roi_parse.h"

namespace {
bool usable(const cv::Rect2d& b) {
  return b.width > 0 && b.height > 0 && std::isfinite(b.x) && std::isfinite(b.y) &&
         std::isfinite(b.width) && std::isfinite(b.height);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cv::Rect2d box(1, 2, 3, 4);
  if (swarmtrack::parseRoi(text.c_str(), &box)) {
    if (!usable(box)) abort();  // whatever it accepts is a usable box
  } else if (box != cv::Rect2d(1, 2, 3, 4)) {
    abort();  // a refused value leaves the box untouched
  }
  std::vector<cv::Rect2d> boxes = {cv::Rect2d(1, 2, 3, 4)};
  if (swarmtrack::parseRois(text.c_str(), &boxes)) {
    if (boxes.empty()) abort();
    for (const cv::Rect2d& b : boxes)
      if (!usable(b)) abort();
  } else if (boxes.size() != 1 || boxes[0] != cv::Rect2d(1, 2, 3, 4)) {
    abort();
  }
  return 0;
}
