#include "swarmtrack/ncc_surface.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/hal/intrin.hpp>

#include "swarmtrack/cpu_features.h"

namespace swarmtrack {

namespace {
constexpr int kLanes = cv::v_int16x8::nlanes;

// The cross term sum I T of one place: `rows` rows of `padded` 16-bit values (a multiple of
// kLanes) of the image from `a` and of the template from `b`, by pairs of products
// (v_dotprod). Two sums, so that each product does not wait for the one before; at most
// 255^2 * 2 * (rows x vectors) / 2 in a lane.
int64_t crossTerm(const int16_t* a, size_t a_step, const int16_t* b, size_t b_step, int rows,
                  int padded) {
  cv::v_int32x4 even = cv::v_setzero_s32(), odd = cv::v_setzero_s32();
  for (int j = 0; j < rows; ++j, a += a_step, b += b_step) {
    int k = 0;
    for (; k + kLanes < padded; k += 2 * kLanes) {
      even = cv::v_dotprod(cv::v_load(a + k), cv::v_load(b + k), even);
      odd = cv::v_dotprod(cv::v_load(a + k + kLanes), cv::v_load(b + k + kLanes), odd);
    }
    if (k < padded) even = cv::v_dotprod(cv::v_load(a + k), cv::v_load(b + k), even);
  }
  return int64_t(cv::v_reduce_sum(even)) + cv::v_reduce_sum(odd);
}

#ifdef SWARMTRACK_HAVE_AVX2_PATHS
// The same with 256-bit vectors where the processor has AVX2 (OpenCV's universal intrinsics
// are 128 bits wide outside OpenCV's own build): 32 values a step in two sums, then 16, then
// the last 8 in 128 bits. The same integer sums, so the same answers.
__attribute__((target("avx2"))) inline __m256i madd16(const int16_t* x, const int16_t* y) {
  return _mm256_madd_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(x)),
                           _mm256_loadu_si256(reinterpret_cast<const __m256i*>(y)));
}

__attribute__((target("avx2"))) int64_t crossTermAvx2(const int16_t* a, size_t a_step,
                                                      const int16_t* b, size_t b_step, int rows,
                                                      int padded) {
  __m256i even = _mm256_setzero_si256(), odd = _mm256_setzero_si256();
  __m128i tail = _mm_setzero_si128();
  for (int j = 0; j < rows; ++j, a += a_step, b += b_step) {
    int k = 0;
    for (; k + 4 * kLanes <= padded; k += 4 * kLanes) {
      even = _mm256_add_epi32(even, madd16(a + k, b + k));
      odd = _mm256_add_epi32(odd, madd16(a + k + 2 * kLanes, b + k + 2 * kLanes));
    }
    if (k + 2 * kLanes <= padded) {
      even = _mm256_add_epi32(even, madd16(a + k, b + k));
      k += 2 * kLanes;
    }
    if (k < padded)
      tail = _mm_add_epi32(
          tail, _mm_madd_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a + k)),
                               _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + k))));
  }
  // Every lane summed in 64 bits (a lane holds fewer products than one of the SSE path's).
  alignas(32) int32_t lanes[20];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), even);
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes + 8), odd);
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes + 16), tail);
  int64_t sum = 0;
  for (int32_t v : lanes) sum += v;
  return sum;
}
#endif

using CrossTerm = int64_t (*)(const int16_t*, size_t, const int16_t*, size_t, int, int);
CrossTerm crossTermHere() {
#ifdef SWARMTRACK_HAVE_AVX2_PATHS
  if (hasAvx2()) return crossTermAvx2;
#endif
  return crossTerm;
}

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
  const int image_row = image.cols * cn + padded;
  const cv::Mat t16 = templ16_.view(cv::Size(padded, ts.height), CV_16S);
  cv::Mat i16 = image16_.view(cv::Size(image_row, image.rows), CV_16S);
  for (int j = 0; j < image.rows; ++j)
    widen(image.ptr<uint8_t>(j), image.cols * cn, i16.ptr<int16_t>(j), image_row);

  const int w = image.cols - ts.width + 1, h = image.rows - ts.height + 1;
  cv::Mat surface = surface_.view(cv::Size(w, h), CV_32F);
  const size_t i16_step = i16.step1(), t16_step = t16.step1();
  const int window = ts.width * cn;
  const CrossTerm cross_term = crossTermHere();  // once a surface, not once a row
  for (int y = 0; y < h; ++y) {
    if (y > 0) {
      addRow(image.ptr<uint8_t>(y + ts.height - 1), values, 1, column, column2);
      addRow(image.ptr<uint8_t>(y - 1), values, -1, column, column2);
    }
    // The first place's window sums, then each place's from the one before.
    int64_t sum[4] = {0, 0, 0, 0}, sum2[4] = {0, 0, 0, 0};
    for (int k = 0; k < window; k += cn)
      for (int c = 0; c < cn; ++c) sum[c] += column[k + c], sum2[c] += column2[k + c];
    float* out = surface.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      if (x > 0)
        for (int c = 0; c < cn; ++c) {
          const int enter = (x + ts.width - 1) * cn + c, leave = (x - 1) * cn + c;
          sum[c] += column[enter] - column[leave];
          sum2[c] += column2[enter] - column2[leave];
        }
      const int64_t cross = cross_term(i16.ptr<int16_t>(y) + x * cn, i16_step,
                                       t16.ptr<int16_t>(0), t16_step, ts.height, padded);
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
