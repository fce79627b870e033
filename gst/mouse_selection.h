// Press, drag and release with the first mouse button draws a new target. Plain C++: the
// element feeds it the display sink's navigation events (in stream pixels).
#pragma once

#include <opencv2/core.hpp>
#include <optional>

namespace swarmtrack {

class MouseSelection {
 public:
  static constexpr double kMinSide = 4;  // a smaller drag is a click, not a selection

  void press(cv::Point2d at) {
    pressed_ = true;
    from_ = at;
  }
  // The box dragged since the press, if it is one.
  std::optional<cv::Rect2d> release(cv::Point2d at) {
    if (!pressed_) return std::nullopt;
    pressed_ = false;
    const cv::Rect2d box(cv::Point2d(std::min(at.x, from_.x), std::min(at.y, from_.y)),
                         cv::Point2d(std::max(at.x, from_.x), std::max(at.y, from_.y)));
    if (box.width < kMinSide || box.height < kMinSide) return std::nullopt;
    return box;
  }
  void cancel() { pressed_ = false; }

 private:
  bool pressed_ = false;
  cv::Point2d from_;
};

}  // namespace swarmtrack
