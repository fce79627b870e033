// libFuzzer target: the `roi` property parser on arbitrary text.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "roi_parse.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cv::Rect2d box(1, 2, 3, 4);
  if (swarmtrack::parseRoi(text.c_str(), &box)) {
    // Whatever it accepts is a usable box.
    if (!(box.width > 0 && box.height > 0) || !std::isfinite(box.x) || !std::isfinite(box.y))
      abort();
  } else if (box != cv::Rect2d(1, 2, 3, 4)) {
    abort();  // a refused value leaves the box untouched
  }
  return 0;
}
