#include "swarmtrack/ncc_surface.h"

#include <algorithm>
#include <cmath>

namespace swarmtrack {

cv::Mat NccSurface::compute(const cv::Mat& image, const cv::Mat& templ) {
  CV_Assert(image.depth() == CV_8U && templ.type() == image.type() &&
            templ.cols <= image.cols && templ.rows <= image.rows && image.channels() <= 4);
  const int cn = image.channels(), row = templ.cols * cn;
  const double n = double(templ.total());
  // The template's per-channel means and its centred norm.
  double mean[4] = {0, 0, 0, 0}, norm = 0.0;
  for (int j = 0; j < templ.rows; ++j)
    for (int k = 0; k < row; ++k) mean[k % cn] += templ.ptr<uint8_t>(j)[k];
  for (int c = 0; c < cn; ++c) mean[c] /= n;
  for (int j = 0; j < templ.rows; ++j)
    for (int k = 0; k < row; ++k) {
      const double d = templ.ptr<uint8_t>(j)[k] - mean[k % cn];
      norm += d * d;
    }
  norm = std::sqrt(norm);

  // Integral images of the image's values and squares, every channel apart.
  const cv::Size isize(image.cols + 1, image.rows + 1);
  cv::Mat sums = sums_.view(isize, CV_64FC(cn)), squares = squares_.view(isize, CV_64FC(cn));
  sums.row(0).setTo(0.0);
  squares.row(0).setTo(0.0);
  for (int y = 0; y < image.rows; ++y) {
    const uint8_t* p = image.ptr<uint8_t>(y);
    const double *s0 = sums.ptr<double>(y), *q0 = squares.ptr<double>(y);
    double *s1 = sums.ptr<double>(y + 1), *q1 = squares.ptr<double>(y + 1);
    double line[4] = {0, 0, 0, 0}, line2[4] = {0, 0, 0, 0};
    for (int c = 0; c < cn; ++c) s1[c] = q1[c] = 0.0;
    for (int x = 0; x < image.cols; ++x)
      for (int c = 0; c < cn; ++c) {
        const double v = p[x * cn + c];
        line[c] += v;
        line2[c] += v * v;
        s1[(x + 1) * cn + c] = s0[(x + 1) * cn + c] + line[c];
        q1[(x + 1) * cn + c] = q0[(x + 1) * cn + c] + line2[c];
      }
  }

  const int w = image.cols - templ.cols + 1, h = image.rows - templ.rows + 1;
  cv::Mat surface = surface_.view(cv::Size(w, h), CV_32F);
  for (int y = 0; y < h; ++y) {
    float* out = surface.ptr<float>(y);
    const double *top = sums.ptr<double>(y), *bottom = sums.ptr<double>(y + templ.rows);
    const double *top2 = squares.ptr<double>(y), *bottom2 = squares.ptr<double>(y + templ.rows);
    for (int x = 0; x < w; ++x) {
      int64_t cross = 0;
      for (int j = 0; j < templ.rows; ++j) {
        const uint8_t* a = image.ptr<uint8_t>(y + j) + x * cn;
        const uint8_t* b = templ.ptr<uint8_t>(j);
        int32_t sum = 0;  // at most 255^2 * 100 * 4 per row
        for (int k = 0; k < row; ++k) sum += int(a[k]) * int(b[k]);  // vectorised
        cross += sum;
      }
      // Centring: sum (I - mean I)(T - mean T) = sum I T - sum_c S_c mean_c.
      double num = double(cross), var = 0.0;
      const int l = x * cn, r = (x + templ.cols) * cn;
      for (int c = 0; c < cn; ++c) {
        const double s = bottom[r + c] - bottom[l + c] - top[r + c] + top[l + c];
        const double q = bottom2[r + c] - bottom2[l + c] - top2[r + c] + top2[l + c];
        num -= s * mean[c];
        var += q - s * s / n;
      }
      const double den = std::sqrt(std::max(0.0, var)) * norm;
      out[x] = den > 1e-6 * n ? float(std::clamp(num / den, -1.0, 1.0)) : 0.f;
    }
  }
  return surface;
}

}  // namespace swarmtrack
