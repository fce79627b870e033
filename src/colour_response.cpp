#include "swarmtrack/colour_response.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace swarmtrack {

void ColourResponse::learn(const cv::Mat& patch, const cv::Rect2d& box, double rate) {
  CV_Assert(patch.type() == CV_8UC3);
  for (cv::Mat& c : counts_) {  // (setTo allocates a scalar buffer on every call)
    c.create(1, kTable, CV_32F);
    std::fill_n(c.ptr<float>(), kTable, 0.f);
  }
  const cv::Rect inner = cv::Rect(box) & cv::Rect(0, 0, patch.cols, patch.rows);
  float* object = counts_[0].ptr<float>();
  float* context = counts_[1].ptr<float>();
  double n_object = 0, n_context = 0;
  for (int y = 0; y < patch.rows; ++y) {
    const uint8_t* p = patch.ptr<uint8_t>(y);
    const bool row_in = y >= inner.y && y < inner.br().y;
    for (int x = 0; x < patch.cols; ++x, p += 3) {
      const int b = binOf(p);
      if (row_in && x >= inner.x && x < inner.br().x) {
        object[b] += 1;
        n_object += 1;
      } else {
        context[b] += 1;
        n_context += 1;
      }
    }
  }
  if (n_object <= 0 || n_context <= 0) return;
  for (int i = 0; i < kTable; ++i) {  // densities
    object[i] = float(object[i] / n_object);
    context[i] = float(context[i] / n_context);
  }
  if (rate >= 1.0 || !trained()) {
    counts_[0].copyTo(object_);
    counts_[1].copyTo(context_);
  } else {
    cv::addWeighted(object_, 1 - rate, counts_[0], rate, 0, object_);
    cv::addWeighted(context_, 1 - rate, counts_[1], rate, 0, context_);
  }
  // Equal priors: 0.5 where neither has the colour.
  ratio_.create(1, kTable, CV_32F);
  const float* o = object_.ptr<float>();
  const float* c = context_.ptr<float>();
  float* r = ratio_.ptr<float>();
  for (int i = 0; i < kTable; ++i) r[i] = o[i] + c[i] > 0 ? o[i] / (o[i] + c[i]) : 0.5f;
}

void ColourResponse::objectness(const cv::Mat& patch) {
  likely_.create(patch.size(), CV_32F);
  const float* r = ratio_.ptr<float>();
  for (int y = 0; y < patch.rows; ++y) {
    const uint8_t* p = patch.ptr<uint8_t>(y);
    float* out = likely_.ptr<float>(y);
    for (int x = 0; x < patch.cols; ++x, p += 3) out[x] = r[binOf(p)];
  }
}

void ColourResponse::respond(const cv::Mat& patch, cv::Size2d box, int cell, cv::Size grid,
                             cv::Mat& response) {
  CV_Assert(patch.type() == CV_8UC3 && trained());
  objectness(patch);
  cv::integral(likely_, sums_, CV_64F);
  response.create(grid, CV_32F);
  const double area = std::max(1.0, box.area());
  const auto clampX = [&](double v) { return std::clamp(int(std::lround(v)), 0, patch.cols); };
  const auto clampY = [&](double v) { return std::clamp(int(std::lround(v)), 0, patch.rows); };
  for (int gy = 0; gy < grid.height; ++gy) {
    float* out = response.ptr<float>(gy);
    const double cy = (gy + 0.5) * cell;
    const int y0 = clampY(cy - box.height / 2), y1 = clampY(cy + box.height / 2);
    const double* top = sums_.ptr<double>(y0);
    const double* bottom = sums_.ptr<double>(y1);
    for (int gx = 0; gx < grid.width; ++gx) {
      const double cx = (gx + 0.5) * cell;
      const int x0 = clampX(cx - box.width / 2), x1 = clampX(cx + box.width / 2);
      out[gx] = float((bottom[x1] - bottom[x0] - top[x1] + top[x0]) / area);
    }
  }
}

}  // namespace swarmtrack
