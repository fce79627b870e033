#include "swarmtrack/bilinear_sampler.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/core/hal/intrin.hpp>

namespace swarmtrack {

namespace {

// A weight of 1: 7 bits, so that a blended pair of rows (at most 255 x 128) is a 16-bit signed
// value, and a pair of those meets its two weights in one v_dotprod.
constexpr int kOne = 128;
constexpr int kShift = 14;  // both weights' bits
// Output bytes a stripe of rows takes before the rows are spread over the cores.
constexpr double kStripeBytes = 1 << 15;

// Output pixel `i`'s left tap and its right tap's weight, at `scale` of a source `limit`
// pixels long: cv::resize's centre mapping, the border repeated.
void tapOf(int i, double scale, int limit, int* at, int* weight) {
  const double u = (i + 0.5) / scale - 0.5;
  if (u <= 0.0 || limit < 2) {
    *at = 0;
    *weight = 0;
    return;
  }
  if (u >= limit - 1) {
    *at = limit - 2;
    *weight = kOne;
    return;
  }
  const int k = int(u);
  *at = k;
  *weight = std::min(kOne, int(std::lround((u - k) * kOne)));
}

}  // namespace

// Stripe i of the output rows: each row's two source rows blended over the columns read
// (vectorised by the compiler) into the stripe's own row of `blended`, then each output byte
// from its two blended taps.
struct BilinearSampler::Rows : cv::ParallelLoopBody {
  const cv::Mat& plane;
  cv::Mat& out;
  const BilinearSampler& s;
  cv::Mat& blended;
  int first_col, cols;  // the source columns read, as bytes: [first_col, first_col + cols)
  int first_row;        // the region's first row in the scaled picture
  double sy;
  int stripes;
  Rows(const cv::Mat& p, cv::Mat& o, const BilinearSampler& sm, cv::Mat& b, int f, int c,
       int r, double scale_y, int n)
      : plane(p), out(o), s(sm), blended(b), first_col(f), cols(c), first_row(r), sy(scale_y),
        stripes(n) {}

  // One channel: four outputs' pairs of taps gathered at once (memcpy: a pair need not be
  // aligned as an int), each pair against its two weights in one product. Returns the bytes
  // done.
  int onePlane(const short* row, uint8_t* o, int bytes) const {
    const int* at = s.x_at_.data();
    const short* w = s.x_pairs_.data();
    const cv::v_int32x4 half = cv::v_setall_s32(1 << (kShift - 1));
    auto four = [&](int j) {
      int p[4];
      for (int k = 0; k < 4; ++k) std::memcpy(&p[k], row + at[j + k], sizeof(int));
      const cv::v_int16x8 pairs = cv::v_reinterpret_as_s16(cv::v_int32x4(p[0], p[1], p[2], p[3]));
      return cv::v_dotprod(pairs, cv::v_load(w + 2 * j), half) >> kShift;
    };
    int j = 0;
    for (; j + 8 <= bytes; j += 8) cv::v_pack_u_store(o + j, cv::v_pack(four(j), four(j + 4)));
    return j;
  }

  // Two to four channels: each output pixel's left and right taps are one load, zipped into
  // pairs that meet the pixel's two weights in one product, two pixels packed at once; 4
  // bytes stored per pixel (the extra ones are the next pixel's, written after). Returns the
  // bytes done.
  int packedPixels(const short* row, uint8_t* o, int bytes, int cn) const {
    const int* at = s.x_at_.data();
    const int* w = s.x_packed_.data();
    const cv::v_int32x4 half = cv::v_setall_s32(1 << (kShift - 1));
    auto pixel = [&](int x) {
      const cv::v_int16x8 v = cv::v_load(row + at[x * cn]);
      cv::v_int16x8 right;
      switch (cn) {
        case 2: right = cv::v_rotate_right<2>(v); break;
        case 3: right = cv::v_rotate_right<3>(v); break;
        default: right = cv::v_rotate_right<4>(v); break;
      }
      cv::v_int16x8 pairs, unused;
      cv::v_zip(v, right, pairs, unused);
      return cv::v_dotprod(pairs, cv::v_reinterpret_as_s16(cv::v_setall_s32(w[x])), half) >> kShift;
    };
    int x = 0;
    uint8_t two[16];
    for (; (x + 1) * cn + 4 <= bytes; x += 2) {
      const cv::v_int16x8 p16 = cv::v_pack(pixel(x), pixel(x + 1));
      cv::v_store(two, cv::v_pack_u(p16, p16));
      std::memcpy(o + x * cn, two, 4);
      std::memcpy(o + (x + 1) * cn, two + 4, 4);
    }
    return x * cn;
  }

  void operator()(const cv::Range& r) const override {
    const int cn = out.channels(), bytes = out.cols * cn;
    for (int i = r.start; i < r.end; ++i) {
      short* row = blended.ptr<short>(i);
      for (int y = i * out.rows / stripes; y < (i + 1) * out.rows / stripes; ++y) {
        int y0, wy;
        tapOf(first_row + y, sy, plane.rows, &y0, &wy);
        const int y1 = std::min(y0 + 1, plane.rows - 1);
        const short lower = short(wy), upper = short(kOne - wy);  // 16-bit products below
        const uint8_t* a = plane.ptr<uint8_t>(y0) + first_col;
        const uint8_t* b = plane.ptr<uint8_t>(y1) + first_col;
        for (int j = 0; j < cols; ++j) row[j] = short(a[j] * upper + b[j] * lower);
        uint8_t* o = out.ptr<uint8_t>(y);
        int j = cn == 1 ? onePlane(row, o, bytes) : packedPixels(row, o, bytes, cn);
        const int* at = s.x_at_.data();
        const short* w = s.x_weight_.data();
        for (; j < bytes; ++j) {
          const int left = row[at[j]], right = row[at[j] + cn];
          o[j] = uint8_t((left * (kOne - w[j]) + right * w[j] + (1 << (kShift - 1))) >> kShift);
        }
      }
    }
  }
};

void BilinearSampler::sample(const cv::Mat& plane, const cv::Rect& region, double sx, double sy,
                             cv::Mat& out) {
  CV_Assert(plane.depth() == CV_8U && plane.channels() <= 4 && out.type() == plane.type() &&
            out.size() == region.size() && !plane.empty() && sx > 0 && sy > 0);
  if (region.empty()) return;
  const int cn = plane.channels();
  const int bytes = region.width * cn;
  x_at_.resize(size_t(bytes));
  x_weight_.resize(size_t(bytes));
  // The left taps rise with x: the first and last outputs' bound the columns read.
  int lo, hi, at, weight;
  tapOf(region.x, sx, plane.cols, &lo, &weight);
  tapOf(region.br().x - 1, sx, plane.cols, &hi, &weight);
  for (int x = 0; x < region.width; ++x) {
    tapOf(region.x + x, sx, plane.cols, &at, &weight);
    for (int c = 0; c < cn; ++c) {
      x_at_[size_t(x * cn + c)] = (at - lo) * cn + c;
      x_weight_[size_t(x * cn + c)] = short(weight);
    }
  }
  if (cn == 1) {  // both weights of each output, left then right
    x_pairs_.resize(size_t(2 * bytes));
    for (size_t j = 0; j < x_weight_.size(); ++j) {
      x_pairs_[2 * j] = short(kOne - x_weight_[j]);
      x_pairs_[2 * j + 1] = x_weight_[j];
    }
  } else {  // per output pixel, its two weights as one 32-bit lane: left in the low half
    x_packed_.resize(size_t(region.width));
    for (int x = 0; x < region.width; ++x) {
      const int wr = x_weight_[size_t(x * cn)];
      x_packed_[size_t(x)] = int(uint32_t(kOne - wr) | (uint32_t(wr) << 16));
    }
  }
  // The right taps reach one column past the last left tap (the same one in a one-column
  // plane, at weight 0).
  const int last = std::min(hi + 1, plane.cols - 1);
  const int cols = (last - lo + 1) * cn;
  const int stripes = std::clamp(int(double(out.total()) * cn / kStripeBytes), 1, region.height);
  // One blended row a stripe, followed by 8 values: a one-column plane's missing right tap
  // and what an 8-value load from the last left tap reads past the row.
  cv::Mat blended = blended_.view({cols + 8, stripes}, CV_16SC1);
  for (int i = 0; i < stripes; ++i)
    std::fill(blended.ptr<short>(i) + cols, blended.ptr<short>(i) + cols + 8, short(0));
  const Rows rows(plane, out, *this, blended, lo * cn, cols, region.y, sy, stripes);
  if (stripes == 1)
    rows(cv::Range(0, 1));
  else
    cv::parallel_for_(cv::Range(0, stripes), rows, stripes);
}

}  // namespace swarmtrack
