#include "swarmtrack/square_sampler.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>

#include "swarmtrack/cpu_features.h"

namespace swarmtrack {

namespace {

// saturate_cast<uint8_t> of n floats (rounded to nearest even, clamped to 0..255), 16 at a
// time where the platform has vectors: the rounding and clamping branch cost more than the
// sums they finish.
void toBytes(const float* in, uint8_t* out, int n) {
  int i = 0;
#if CV_SIMD128
  for (; i + 16 <= n; i += 16) {
    const cv::v_int16x8 lo = cv::v_pack(cv::v_round(cv::v_load(in + i)),
                                        cv::v_round(cv::v_load(in + i + 4)));
    const cv::v_int16x8 hi = cv::v_pack(cv::v_round(cv::v_load(in + i + 8)),
                                        cv::v_round(cv::v_load(in + i + 12)));
    cv::v_store(out + i, cv::v_pack_u(lo, hi));
  }
#endif
  for (; i < n; ++i) out[i] = cv::saturate_cast<uint8_t>(in[i]);
}

// The vertical pass's two steps over a line of n frame values: line = w x in, and
// line += w x in (a multiply, then an add: no fused multiply-add, so every path rounds alike).
void setScaled(const uint8_t* in, float w, float* line, int n) {
  for (int k = 0; k < n; ++k) line[k] = w * in[k];
}
void addScaled(const uint8_t* in, float w, float* line, int n) {
  for (int k = 0; k < n; ++k) line[k] += w * in[k];
}

#ifdef SWARMTRACK_HAVE_AVX2_PATHS
// The same 16 values at a time where the processor has AVX2 (cpu_features.h): the pass that
// costs most of a ragdoll's window samples (a third of the sampler on Deer).
template <bool kAdd>
__attribute__((target("avx2"))) void scaledAvx2(const uint8_t* in, float w, float* line, int n) {
  const __m256 weight = _mm256_set1_ps(w);
  int k = 0;
  for (; k + 16 <= n; k += 16) {
    const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + k));
    const __m256 lo = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(bytes));
    const __m256 hi = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_srli_si128(bytes, 8)));
    __m256 a = _mm256_mul_ps(weight, lo), b = _mm256_mul_ps(weight, hi);
    if (kAdd) {
      a = _mm256_add_ps(_mm256_loadu_ps(line + k), a);
      b = _mm256_add_ps(_mm256_loadu_ps(line + k + 8), b);
    }
    _mm256_storeu_ps(line + k, a);
    _mm256_storeu_ps(line + k + 8, b);
  }
  if (kAdd)
    addScaled(in + k, w, line + k, n - k);
  else
    setScaled(in + k, w, line + k, n - k);
}

#endif

using Scaled = void (*)(const uint8_t*, float, float*, int);
// The two steps of the vertical pass this processor takes.
void scaledSteps(Scaled* set, Scaled* add) {
  *set = setScaled;
  *add = addScaled;
#ifdef SWARMTRACK_HAVE_AVX2_PATHS
  if (hasAvx2()) *set = scaledAvx2<false>, *add = scaledAvx2<true>;
#endif
}

}  // namespace

// Output pixel i covers [i, i + 1) * side / size of the square. Shrinking, each source pixel
// weighs by its overlap with that interval (INTER_AREA); enlarging, the two source pixels
// around the interval's centre weigh by distance (INTER_LINEAR). Sources are clamped to
// 0..limit-1, which replicates the border.
void SquareSampler::Axis::build(int start, int side, int size, int limit) {
  taps.clear();
  first.clear();
  const double scale = double(side) / size;
  // Room for twice this scale's taps: a ragdoll whose scale creeps up does not reallocate.
  taps.reserve(size_t(size) * (size_t(std::ceil(scale)) + 1) * 2);
  first.reserve(size_t(size) + 1);
  auto clamped = [&](int k) { return std::clamp(start + k, 0, limit - 1); };
  for (int i = 0; i < size; ++i) {
    first.push_back(int(taps.size()));
    if (scale > 1.0) {
      const double lo = i * scale, hi = (i + 1) * scale;
      for (int k = int(std::floor(lo)); k < int(std::ceil(hi)) && k < side; ++k) {
        const double overlap = std::min(hi, k + 1.0) - std::max(lo, double(k));
        if (overlap > 1e-9) taps.push_back({clamped(k), float(overlap / scale)});
      }
    } else {
      const double c = (i + 0.5) * scale - 0.5;
      const int k = int(std::floor(c));
      const float f = float(c - k);
      taps.push_back({clamped(std::max(k, 0)), 1.0f - f});
      taps.push_back({clamped(std::min(k + 1, side - 1)), f});
    }
  }
  first.push_back(int(taps.size()));
}

// Output pixel i covers [start + i s, start + (i + 1) s), s = side / size. Shrinking, each
// source pixel weighs by its overlap (or, past max_taps source pixels, max_taps evenly spaced
// ones weigh alike); enlarging, the two nearest source pixels weigh by distance.
void SquareSampler::Axis::build(double start, double side, int size, int limit, int max_taps) {
  taps.clear();
  first.clear();
  // At most max_taps + 1 taps an output pixel whatever the scale: reserved once, so a growing
  // region never reallocates.
  taps.reserve(size_t(size) * size_t(max_taps + 1));
  first.reserve(size_t(size) + 1);
  const double scale = side / size;
  auto clamped = [&](int k) { return std::clamp(k, 0, limit - 1); };
  for (int i = 0; i < size; ++i) {
    first.push_back(int(taps.size()));
    const double lo = start + i * scale, hi = lo + scale;
    if (scale > max_taps) {
      for (int t = 0; t < max_taps; ++t)
        taps.push_back({clamped(int(std::floor(lo + (t + 0.5) * scale / max_taps))),
                        1.0f / float(max_taps)});
    } else if (scale > 1.0) {
      for (int k = int(std::floor(lo)); k < int(std::ceil(hi)); ++k) {
        const double overlap = std::min(hi, k + 1.0) - std::max(lo, double(k));
        if (overlap > 1e-9) taps.push_back({clamped(k), float(overlap / scale)});
      }
    } else {
      const double c = lo + 0.5 * scale - 0.5;
      const int k = int(std::floor(c));
      const float f = float(c - k);
      taps.push_back({clamped(k), 1.0f - f});
      taps.push_back({clamped(k + 1), f});
    }
  }
  first.push_back(int(taps.size()));
}

// Vertical pass first, on contiguous frame rows (it vectorises), then the horizontal one on
// the size output rows only.
template <int CN>
void SquareSampler::resample(const cv::Mat& frame, cv::Size size, cv::Mat& out) {
  auto bySource = [](const Tap& a, const Tap& b) { return a.source < b.source; };
  const int col0 = std::min_element(x_.taps.begin(), x_.taps.end(), bySource)->source;
  const int col1 = std::max_element(x_.taps.begin(), x_.taps.end(), bySource)->source;
  const int span = (col1 - col0 + 1) * CN;
  // The widest span there can be, and one value more: the horizontal pass reads and writes
  // whole vectors of four.
  line_.reserve(size_t(frame.cols) * CN + 1);
  line_.resize(size_t(span) + 1);
  sums_.resize(size_t(size.width) * CN + 1);
  line_[size_t(span)] = 0.0f;
  Scaled set, add;
  scaledSteps(&set, &add);
  for (int j = 0; j < size.height; ++j) {
    // The first tap sets the line (as adding it to zeros would), the others add to it.
    const int t0 = y_.first[j], t1 = y_.first[j + 1];
    if (t0 == t1) std::fill(line_.begin(), line_.end(), 0.0f);
    for (int t = t0; t < t1; ++t) {
      const float w = y_.taps[t].weight;
      const uint8_t* in = frame.ptr<uint8_t>(y_.taps[t].source) + col0 * CN;
      (t == t0 ? set : add)(in, w, line_.data(), span);
    }
    float* o = sums_.data();
    for (int i = 0; i < size.width; ++i, o += CN) {
#if CV_SIMD128
      if constexpr (CN >= 3) {  // a pixel's channels as one vector (the fourth lane ignored)
        cv::v_float32x4 sum = cv::v_setzero_f32();
        for (int t = x_.first[i]; t < x_.first[i + 1]; ++t)
          sum = sum + cv::v_setall_f32(x_.taps[t].weight) *
                          cv::v_load(line_.data() + (x_.taps[t].source - col0) * CN);
        cv::v_store(o, sum);
        continue;
      }
#endif
      float sum[CN] = {};
      for (int t = x_.first[i]; t < x_.first[i + 1]; ++t) {
        const float* px = line_.data() + (x_.taps[t].source - col0) * CN;
        const float w = x_.taps[t].weight;
        for (int c = 0; c < CN; ++c) sum[c] += w * px[c];
      }
      for (int c = 0; c < CN; ++c) o[c] = sum[c];
    }
    toBytes(sums_.data(), out.ptr<uint8_t>(j), size.width * CN);
  }
}

void SquareSampler::sample(const cv::Mat& frame, const cv::Rect& square, int size, cv::Mat& out) {
  CV_Assert(frame.depth() == CV_8U && frame.channels() <= 4 && !frame.empty() && size > 0 &&
            square.width > 0 && square.height > 0);
  x_.build(square.x, square.width, size, frame.cols);
  y_.build(square.y, square.height, size, frame.rows);
  out.create(size, size, frame.type());
  resampleAll(frame, cv::Size(size, size), out);
}

void SquareSampler::sample(const cv::Mat& frame, const cv::Rect2d& region, cv::Size size,
                           cv::Mat& out, int max_taps) {
  CV_Assert(frame.depth() == CV_8U && frame.channels() <= 4 && !frame.empty() &&
            size.width > 0 && size.height > 0 && region.width > 0 && region.height > 0 &&
            max_taps > 0);
  x_.build(region.x, region.width, size.width, frame.cols, max_taps);
  y_.build(region.y, region.height, size.height, frame.rows, max_taps);
  out.create(size, frame.type());
  resampleAll(frame, size, out);
}

void SquareSampler::resampleAll(const cv::Mat& frame, cv::Size size, cv::Mat& out) {
  switch (frame.channels()) {  // the channel count as a constant, so the tap loops unroll
    case 1: resample<1>(frame, size, out); break;
    case 2: resample<2>(frame, size, out); break;
    case 3: resample<3>(frame, size, out); break;
    default: resample<4>(frame, size, out); break;
  }
}

}  // namespace swarmtrack
