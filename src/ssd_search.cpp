#include "swarmtrack/ssd_search.h"

#include <algorithm>
#include <opencv2/core/hal/intrin.hpp>

#include "swarmtrack/cpu_features.h"

namespace swarmtrack {

namespace {

constexpr int kLanes = 4;        // 32-bit sums per vector (v_int32x4)
constexpr int kMaxVectors = 8;   // sums kept in registers at once: 32 places of a row
constexpr int kBlock = kLanes * kMaxVectors;
constexpr int kWideLanes = 8;    // with AVX2: 32-bit sums per 256-bit vector

// A template's two neighbouring values as one 32-bit word: the pair v_dotprod multiplies
// with a pair of window values.
int32_t packed(int a, int b) { return int32_t(uint32_t(uint16_t(a)) | (uint32_t(uint16_t(b)) << 16)); }

// The cross term of VECTORS * 4 places of one surface row, from `x0` on.
template <int VECTORS>
void crossRow(const int16_t* pairs, size_t channel_stride, size_t row_stride, int rows,
              int channels, const int32_t* taps, int taps_per_row, int x0, int32_t* out) {
  cv::v_int32x4 sum[VECTORS];
  for (auto& s : sum) s = cv::v_setzero_s32();
  for (int c = 0; c < channels; ++c)
    for (int j = 0; j < rows; ++j) {
      const int16_t* row = pairs + c * channel_stride + j * row_stride + 2 * x0;
      const int32_t* t = taps + (c * rows + j) * taps_per_row;
      for (int p = 0; p < taps_per_row; ++p) {
        const cv::v_int16x8 tap = cv::v_reinterpret_as_s16(cv::v_setall_s32(t[p]));
        const int16_t* src = row + 4 * p;  // pair x + 2p for the first place x
        for (int q = 0; q < VECTORS; ++q)
          sum[q] = cv::v_dotprod(cv::v_load(src + 2 * kLanes * q), tap, sum[q]);
      }
    }
  for (int q = 0; q < VECTORS; ++q) cv::v_store(out + kLanes * q, sum[q]);
}

using CrossRow = void (*)(const int16_t*, size_t, size_t, int, int, const int32_t*, int, int,
                          int32_t*);
constexpr CrossRow kCrossRow[kMaxVectors + 1] = {
    nullptr,        crossRow<1>, crossRow<2>, crossRow<3>, crossRow<4>,
    crossRow<5>, crossRow<6>, crossRow<7>, crossRow<8>};

#ifdef SWARMTRACK_HAVE_AVX2_PATHS
// The same with 256-bit vectors, where the processor has AVX2 (OpenCV's universal intrinsics
// are 128 bits wide outside OpenCV's own build): twice the places per instruction.
template <int VECTORS>
__attribute__((target("avx2"))) void crossRowAvx2(const int16_t* pairs, size_t channel_stride,
                                                  size_t row_stride, int rows, int channels,
                                                  const int32_t* taps, int taps_per_row, int x0,
                                                  int32_t* out) {
  __m256i sum[VECTORS];
  for (auto& s : sum) s = _mm256_setzero_si256();
  for (int c = 0; c < channels; ++c)
    for (int j = 0; j < rows; ++j) {
      const int16_t* row = pairs + c * channel_stride + j * row_stride + 2 * x0;
      const int32_t* t = taps + (c * rows + j) * taps_per_row;
      for (int p = 0; p < taps_per_row; ++p) {
        const __m256i tap = _mm256_set1_epi32(t[p]);
        const int16_t* src = row + 4 * p;
        for (int q = 0; q < VECTORS; ++q) {
          const __m256i w = _mm256_loadu_si256(
              reinterpret_cast<const __m256i*>(src + 2 * kWideLanes * q));
          sum[q] = _mm256_add_epi32(sum[q], _mm256_madd_epi16(w, tap));
        }
      }
    }
  for (int q = 0; q < VECTORS; ++q)
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + kWideLanes * q), sum[q]);
}

constexpr CrossRow kCrossRowAvx2[kBlock / kWideLanes + 1] = {
    nullptr, crossRowAvx2<1>, crossRowAvx2<2>, crossRowAvx2<3>, crossRowAvx2<4>};
#endif

// One window row's channels apart, as 16-bit values: `lines` holds `cn` lines `stride` apart.
void deinterleaveRow(const uint8_t* in, int cols, int cn, int16_t* lines, size_t stride) {
  int x = 0;
#if CV_SIMD128
  if (cn == 3) {  // BGR, what the ragdoll's parts see: 16 pixels per load
    for (; x + 16 <= cols; x += 16) {
      cv::v_uint8x16 v[3];
      cv::v_load_deinterleave(in + 3 * x, v[0], v[1], v[2]);
      for (int c = 0; c < 3; ++c) {
        cv::v_uint16x8 lo, hi;
        cv::v_expand(v[c], lo, hi);
        cv::v_store(lines + c * stride + x, cv::v_reinterpret_as_s16(lo));
        cv::v_store(lines + c * stride + x + 8, cv::v_reinterpret_as_s16(hi));
      }
    }
  }
#endif
  for (; x < cols; ++x)
    for (int c = 0; c < cn; ++c) lines[c * stride + x] = in[x * cn + c];
}

}  // namespace

void SsdSearch::prepare(const cv::Mat& window, cv::Size templ) {
  CV_Assert(window.depth() == CV_8U && window.isContinuous() && window.channels() <= 4 &&
            templ.width >= 1 && templ.height >= 1 && templ.width <= window.cols &&
            templ.height <= window.rows);
  window_ = window.size();
  templ_ = templ;
  cn_ = window.channels();
  const int w = window.cols - templ.width + 1, h = window.rows - templ.height + 1;
  const int taps_per_row = (templ.width + 1) / 2;
  places_ = (w + kWideLanes - 1) / kWideLanes * kWideLanes;  // whole vectors of either width
  // The last vector's last place reads pair places_ - 1 + 2 (taps_per_row - 1), and its
  // second value one further: zeros beyond the window.
  row_pairs_ = size_t(places_ + 2 * taps_per_row);
  pairs_.resize(size_t(cn_) * window.rows * row_pairs_ * 2);
  // Each channel of a row, zeros beyond the window, and room for a whole vector more.
  const size_t line = std::max(row_pairs_ + 1, size_t(window.cols)) + kLanes * 2;
  line_.assign(size_t(cn_) * line, 0);
  pixel_squares_.resize(size_t(window.cols));
  row_squares_.resize(size_t(window.rows) * w);
  const int cols = window.cols;  // a local: the stores below could alias window's members
  for (int r = 0; r < window.rows; ++r) {
    deinterleaveRow(window.ptr<uint8_t>(r), cols, cn_, line_.data(), line);
    for (int c = 0; c < cn_; ++c) {
      const int16_t* in = line_.data() + c * line;
      int16_t* out = pairs_.data() + (size_t(c) * window.rows + r) * row_pairs_ * 2;
      size_t x = 0;
#if CV_SIMD128
      for (; x + 8 <= row_pairs_; x += 8) {  // (w[x], w[x + 1]) for 8 x: two zipped loads
        cv::v_int16x8 lo, hi;
        cv::v_zip(cv::v_load(in + x), cv::v_load(in + x + 1), lo, hi);
        cv::v_store(out + 2 * x, lo);
        cv::v_store(out + 2 * x + 8, hi);
      }
#endif
      for (; x < row_pairs_; ++x) {
        out[2 * x] = in[x];
        out[2 * x + 1] = in[x + 1];
      }
    }
    // Each pixel's squares over its channels, then summed over the template's width.
    int32_t* squares = pixel_squares_.data();
    std::fill(squares, squares + cols, 0);
    for (int c = 0; c < cn_; ++c) {
      const int16_t* in = line_.data() + c * line;
      for (int x = 0; x < cols; ++x) squares[x] += int32_t(in[x]) * in[x];
    }
    int32_t* out = row_squares_.data() + size_t(r) * w;
    int32_t s = 0;
    for (int k = 0; k < templ.width; ++k) s += squares[k];
    out[0] = s;
    for (int x = 1; x < w; ++x) out[x] = s += squares[x - 1 + templ.width] - squares[x - 1];
  }
  // ... then down over its height, a whole row at a time.
  squares_.create(h, w, CV_32S);
  int32_t* first = squares_.ptr<int32_t>(0);
  std::fill(first, first + w, 0);
  for (int j = 0; j < templ.height; ++j) {
    const int32_t* in = row_squares_.data() + size_t(j) * w;
    for (int x = 0; x < w; ++x) first[x] += in[x];
  }
  for (int y = 1; y < h; ++y) {
    const int32_t* above = squares_.ptr<int32_t>(y - 1);
    const int32_t* come = row_squares_.data() + size_t(y - 1 + templ.height) * w;
    const int32_t* gone = row_squares_.data() + size_t(y - 1) * w;
    int32_t* out = squares_.ptr<int32_t>(y);
    for (int x = 0; x < w; ++x) out[x] = above[x] + come[x] - gone[x];
  }
  ready_ = true;
}

void SsdSearch::surface(const cv::Mat& templ, cv::Mat& out) {
  CV_Assert(preparedFor(templ.size()) && templ.depth() == CV_8U && templ.channels() == cn_ &&
            templ.isContinuous());
  const int taps_per_row = (templ.cols + 1) / 2;
  taps_.resize(size_t(cn_) * templ.rows * taps_per_row);
  int32_t templ_squares = 0;
  for (int c = 0; c < cn_; ++c)
    for (int j = 0; j < templ.rows; ++j) {
      const uint8_t* in = templ.ptr<uint8_t>(j) + c;
      int32_t* t = taps_.data() + (size_t(c) * templ.rows + j) * taps_per_row;
      for (int i = 0; i < templ.cols; ++i) templ_squares += int32_t(in[i * cn_]) * in[i * cn_];
      for (int p = 0; p < taps_per_row; ++p)
        t[p] = packed(in[2 * p * cn_], 2 * p + 1 < templ.cols ? in[(2 * p + 1) * cn_] : 0);
    }
  const int w = squares_.cols, h = squares_.rows;
  const double norm = 1.0 / double(templ.total() * cn_);
  const size_t row_stride = row_pairs_ * 2, channel_stride = size_t(window_.height) * row_stride;
  out.create(h, w, CV_32F);
  alignas(32) int32_t cross[kBlock];
#ifdef SWARMTRACK_HAVE_AVX2_PATHS
  const bool wide = hasAvx2();  // once a surface, not once a block
#endif
  for (int y = 0; y < h; ++y) {
    const int32_t* squares = squares_.ptr<int32_t>(y);
    float* row = out.ptr<float>(y);
    for (int x0 = 0; x0 < w; x0 += kBlock) {
      const int places = std::min(kBlock, places_ - x0);
      const CrossRow cross_row =
#ifdef SWARMTRACK_HAVE_AVX2_PATHS
          wide ? kCrossRowAvx2[places / kWideLanes] :
#endif
                   kCrossRow[places / kLanes];
      cross_row(pairs_.data() + y * row_stride, channel_stride, row_stride, templ.rows, cn_,
                taps_.data(), taps_per_row, x0, cross);
      for (int x = x0; x < std::min(w, x0 + kBlock); ++x)
        row[x] = float((squares[x] - 2 * cross[x - x0] + templ_squares) * norm);
    }
  }
}

}  // namespace swarmtrack
