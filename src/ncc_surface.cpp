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

// Adds (sign 1) or removes (-1) one image row's values and squares to the column sums.
void addRow(const uint8_t* row, int values, int sign, int32_t* sums, int32_t* squares) {
  for (int k = 0; k < values; ++k) {
    const int v = row[k];
    sums[k] += sign * v;
    squares[k] += sign * v * v;
  }
}
}  // namespace

void NccSurface::setTemplate(const cv::Mat& templ) {
  // Column sums of squares are 32-bit: 255^2 times the template's height must fit.
  CV_Assert(templ.depth() == CV_8U && templ.channels() <= 4 && !templ.empty() &&
            templ.rows < 33000);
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

  // The image's sums and sums of squares down the template's height, per column and channel,
  // for the places of one output row: moved down a row at a time (add the row entering the
  // window, drop the one leaving it). Integers, so every window sum is exact; they are small
  // enough to stay in cache where integral images of doubles were not.
  const int values = image.cols * cn;
  cv::Mat columns = columns_.view(cv::Size(values, 2), CV_32S);
  int32_t* column = columns.ptr<int32_t>(0);
  int32_t* column2 = columns.ptr<int32_t>(1);
  std::fill(column, column + values, 0);
  std::fill(column2, column2 + values, 0);
  for (int j = 0; j < ts.height; ++j) addRow(image.ptr<uint8_t>(j), values, 1, column, column2);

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
  const int window = ts.width * cn;
  for (int y = 0; y < h; ++y) {
    if (y > 0) {
      addRow(image.ptr<uint8_t>(y + ts.height - 1), values, 1, column, column2);
      addRow(image.ptr<uint8_t>(y - 1), values, -1, column, column2);
    }
    // The first place's window sums, then each place's from the one before.
    int64_t sum[4] = {0, 0, 0, 0}, sum2[4] = {0, 0, 0, 0};
    for (int k = 0; k < window; ++k) sum[k % cn] += column[k], sum2[k % cn] += column2[k];
    float* out = surface.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      if (x > 0)
        for (int c = 0; c < cn; ++c) {
          const int enter = (x + ts.width - 1) * cn + c, leave = (x - 1) * cn + c;
          sum[c] += column[enter] - column[leave];
          sum2[c] += column2[enter] - column2[leave];
        }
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
      for (int c = 0; c < cn; ++c) {
        const double s = double(sum[c]), q = double(sum2[c]);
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
