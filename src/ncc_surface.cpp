#include "swarmtrack/ncc_surface.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/hal/intrin.hpp>

namespace swarmtrack {

namespace {
constexpr int kLanes = cv::v_int16x8::nlanes;

// Values widened to 16 bits, then zeros up to `length`.
void widen(const uint8_t* from, int values, int16_t* to, int length) {
  for (int k = 0; k < values; ++k) to[k] = from[k];
  std::fill(to + values, to + length, int16_t(0));
}
}  // namespace

void NccSurface::setTemplate(const cv::Mat& templ) {
  CV_Assert(templ.depth() == CV_8U && templ.channels() <= 4 && !templ.empty());
  const int cn = templ.channels(), row = templ.cols * cn;
  const double n = double(templ.total());
  templ_size_ = templ.size();
  templ_type_ = templ.type();
  for (double& m : mean_) m = 0.0;
  norm_ = 0.0;
  for (int j = 0; j < templ.rows; ++j)
    for (int k = 0; k < row; k += cn)
      for (int c = 0; c < cn; ++c) mean_[c] += templ.ptr<uint8_t>(j)[k + c];
  for (int c = 0; c < cn; ++c) mean_[c] /= n;
  for (int j = 0; j < templ.rows; ++j)
    for (int k = 0; k < row; k += cn)
      for (int c = 0; c < cn; ++c) {
        const double d = templ.ptr<uint8_t>(j)[k + c] - mean_[c];
        norm_ += d * d;
      }
  norm_ = std::sqrt(norm_);
  padded_ = (row + kLanes - 1) / kLanes * kLanes;
  cv::Mat t16 = templ16_.view(cv::Size(padded_, templ.rows), CV_16S);
  for (int j = 0; j < templ.rows; ++j)
    widen(templ.ptr<uint8_t>(j), row, t16.ptr<int16_t>(j), padded_);
}

cv::Mat NccSurface::compute(const cv::Mat& image) {
  CV_Assert(templ_type_ >= 0 && image.type() == templ_type_ &&
            templ_size_.width <= image.cols && templ_size_.height <= image.rows);
  const cv::Size ts = templ_size_;
  const int cn = image.channels(), padded = padded_;
  const double n = double(ts.area()), norm = norm_;
  const double* mean = mean_;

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

  // The cross term sum I T, by pairs of 16-bit products (v_dotprod): the image's rows widened
  // with room for the last place's padded template row, so every place reads whole vectors
  // and the template's padding adds 0.
  const int lanes = kLanes;
  const int image_row = image.cols * cn + padded;
  const cv::Mat t16 = templ16_.view(cv::Size(padded, ts.height), CV_16S);
  cv::Mat i16 = image16_.view(cv::Size(image_row, image.rows), CV_16S);
  for (int j = 0; j < image.rows; ++j)
    widen(image.ptr<uint8_t>(j), image.cols * cn, i16.ptr<int16_t>(j), image_row);

  const int w = image.cols - ts.width + 1, h = image.rows - ts.height + 1;
  cv::Mat surface = surface_.view(cv::Size(w, h), CV_32F);
  for (int y = 0; y < h; ++y) {
    float* out = surface.ptr<float>(y);
    const double *top = sums.ptr<double>(y), *bottom = sums.ptr<double>(y + ts.height);
    const double *top2 = squares.ptr<double>(y), *bottom2 = squares.ptr<double>(y + ts.height);
    for (int x = 0; x < w; ++x) {
      // Two sums, so that each product does not wait for the one before; at most 255^2 * 2
      // * (rows x vectors) / 2 in a lane.
      cv::v_int32x4 even = cv::v_setzero_s32(), odd = cv::v_setzero_s32();
      for (int j = 0; j < ts.height; ++j) {
        const int16_t* a = i16.ptr<int16_t>(y + j) + x * cn;
        const int16_t* b = t16.ptr<int16_t>(j);
        int k = 0;
        for (; k + lanes < padded; k += 2 * lanes) {
          even = cv::v_dotprod(cv::v_load(a + k), cv::v_load(b + k), even);
          odd = cv::v_dotprod(cv::v_load(a + k + lanes), cv::v_load(b + k + lanes), odd);
        }
        if (k < padded) even = cv::v_dotprod(cv::v_load(a + k), cv::v_load(b + k), even);
      }
      const int64_t cross = int64_t(cv::v_reduce_sum(even)) + cv::v_reduce_sum(odd);
      // Centring: sum (I - mean I)(T - mean T) = sum I T - sum_c S_c mean_c.
      double num = double(cross), var = 0.0;
      const int l = x * cn, r = (x + ts.width) * cn;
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
