#include "swarmtrack/cell_features.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/core/hal/intrin.hpp>

namespace swarmtrack {

namespace {

// Gray levels (0..1) of n BGR pixels, 16 at a time where the platform has vectors: the same
// products and sums, in the same order, as the scalar loop that does the rest.
void grayLevels(const uint8_t* p, float* g, int n) {
  constexpr float kB = 0.114f / 255, kG = 0.587f / 255, kR = 0.299f / 255;
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 vb = cv::v_setall_f32(kB), vg = cv::v_setall_f32(kG),
                        vr = cv::v_setall_f32(kR);
  auto floats = [](const cv::v_uint8x16& v, cv::v_float32x4 out[4]) {
    cv::v_uint16x8 lo, hi;
    cv::v_expand(v, lo, hi);
    cv::v_uint32x4 a, b, c, d;
    cv::v_expand(lo, a, b);
    cv::v_expand(hi, c, d);
    out[0] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(a));
    out[1] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(b));
    out[2] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(c));
    out[3] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(d));
  };
  for (; x + 16 <= n; x += 16, p += 48) {
    cv::v_uint8x16 b8, g8, r8;
    cv::v_load_deinterleave(p, b8, g8, r8);
    cv::v_float32x4 b[4], gr[4], r[4];
    floats(b8, b);
    floats(g8, gr);
    floats(r8, r);
    for (int k = 0; k < 4; ++k) cv::v_store(g + x + 4 * k, vb * b[k] + vg * gr[k] + vr * r[k]);
  }
#endif
  for (; x < n; ++x, p += 3) g[x] = kB * p[0] + kG * p[1] + kR * p[2];
}

}  // namespace

void CellFeatures::compute(const cv::Mat& patch, int cell, bool colour,
                           std::vector<cv::Mat>& out) {
  CV_Assert(patch.type() == CV_8UC3 && cell > 0 && patch.cols % cell == 0 &&
            patch.rows % cell == 0);
  const int cw = patch.cols / cell, ch = patch.rows / cell;
  out.resize(size_t(channels(colour)));
  for (auto& m : out) m.create(ch, cw, CV_32F);
  gray_.create(patch.size(), CV_32F);
  for (int y = 0; y < patch.rows; ++y)
    grayLevels(patch.ptr<uint8_t>(y), gray_.ptr<float>(y), patch.cols);
  spreadOverCells(patch.size(), cell);
  gradients();
  orientationBins();
  vote(cw, ch);
  normalise(cw, ch, out);
  meansAndColours(patch, cell, colour, out);
}

// Which two cells each column and row votes into, and with what weights (bilinear).
void CellFeatures::spreadOverCells(cv::Size size, int cell) {
  const float inv_cell = 1.0f / float(cell);
  auto spread = [&](int n, int cells, std::vector<Spread>& table) {
    table.resize(size_t(n));
    for (int i = 0; i < n; ++i) {
      const float c = (i + 0.5f) * inv_cell - 0.5f;
      const int c0 = int(std::floor(c));
      const float w1 = c - float(c0);
      // A vote outside the grid is dropped: weight 0 on a clamped cell.
      table[size_t(i)] = {std::max(c0, 0), std::min(c0 + 1, cells - 1),
                          c0 >= 0 ? 1.0f - w1 : 0.0f, c0 + 1 < cells ? w1 : 0.0f};
    }
  };
  spread(size.width, size.width / cell, xs_);
  spread(size.height, size.height / cell, ys_);
}

// Each pixel's gradient (central differences, edges replicated), its magnitude and its
// orientation, a whole patch at a time so that OpenCV's vectorised kernels do the sums.
// (The differences by hand: cv::Sobel builds its filter, and allocates, at every call.)
void CellFeatures::gradients() {
  const int cols = gray_.cols, rows = gray_.rows;
  dx_.create(gray_.size(), CV_32F);
  dy_.create(gray_.size(), CV_32F);
  for (int y = 0; y < rows; ++y) {
    const float* up = gray_.ptr<float>(std::max(0, y - 1));
    const float* row = gray_.ptr<float>(y);
    const float* down = gray_.ptr<float>(std::min(rows - 1, y + 1));
    float* gx = dx_.ptr<float>(y);
    float* gy = dy_.ptr<float>(y);
    gx[0] = row[std::min(cols - 1, 1)] - row[0];
    for (int x = 1; x + 1 < cols; ++x) gx[x] = row[x + 1] - row[x - 1];
    if (cols > 1) gx[cols - 1] = row[cols - 1] - row[cols - 2];
    for (int x = 0; x < cols; ++x) gy[x] = down[x] - up[x];
  }
  magnitude_.create(gray_.size(), CV_32F);
  angle_.create(gray_.size(), CV_32F);
  const int n = rows * cols;
  cv::hal::magnitude32f(dx_.ptr<float>(), dy_.ptr<float>(), magnitude_.ptr<float>(), n);
  cv::hal::fastAtan32f(dy_.ptr<float>(), dx_.ptr<float>(), angle_.ptr<float>(), n, true);
}

// Each pixel's first orientation bin and the next one's weight, a patch at a time (in
// vectors where the platform has them: the same operations as the scalar loop).
void CellFeatures::orientationBins() {
  constexpr int nb = kOrientations;
  const int n = int(angle_.total());
  bin_.create(angle_.size(), CV_32S);
  bin_weight_.create(angle_.size(), CV_32F);
  const float* angles = angle_.ptr<float>();
  int* bins = bin_.ptr<int>();
  float* next = bin_weight_.ptr<float>();
  int i = 0;
#if CV_SIMD128
  const cv::v_float32x4 half_turn = cv::v_setall_f32(180.0f), zero = cv::v_setzero_f32(),
                        per_degree = cv::v_setall_f32(nb / 180.0f),
                        half = cv::v_setall_f32(0.5f);
  const cv::v_int32x4 minus_one = cv::v_setall_s32(-1);
  for (; i + 4 <= n; i += 4) {
    cv::v_float32x4 angle = cv::v_load(angles + i);
    angle = cv::v_select(angle >= half_turn, angle - half_turn, angle);
    const cv::v_float32x4 b = angle * per_degree - half;
    const cv::v_int32x4 b0 = cv::v_select(cv::v_reinterpret_as_s32(b < zero), minus_one,
                                          cv::v_trunc(b));
    cv::v_store(next + i, b - cv::v_cvt_f32(b0));
    cv::v_store(bins + i, b0);
  }
#endif
  for (; i < n; ++i) {
    const float angle = angles[i] >= 180.0f ? angles[i] - 180.0f : angles[i];  // unsigned
    const float b = angle * (nb / 180.0f) - 0.5f;  // -0.5 .. nb - 0.5
    const int b0 = b < 0.0f ? -1 : int(b);         // floor, without its slow emulation
    next[i] = b - float(b0);
    bins[i] = b0;
  }
}

// Every pixel votes its gradient magnitude into the two nearest orientations and, spread
// bilinearly, into the four nearest cells: a shift of a pixel changes the cells smoothly.
void CellFeatures::vote(int cw, int ch) {
  constexpr int nb = kOrientations;
  const int cols = magnitude_.cols, rows = magnitude_.rows;
  hist_.create(ch, cw * nb, CV_32F);
  std::fill(hist_.ptr<float>(), hist_.ptr<float>() + hist_.total(), 0.0f);  // setTo allocates
  for (int y = 0; y < rows; ++y) {
    const float* mags = magnitude_.ptr<float>(y);
    const int* bins = bin_.ptr<int>(y);
    const float* next = bin_weight_.ptr<float>(y);
    const Spread sy = ys_[size_t(y)];
    float* h0 = hist_.ptr<float>(sy.c0);
    float* h1 = hist_.ptr<float>(sy.c1);
    for (int x = 0; x < cols; ++x) {
      const float mag = mags[x];
      if (mag < 1e-6f) continue;
      int b0 = bins[x];
      const float wb1 = next[x], wb0 = 1.0f - wb1;
      const int b1 = b0 + 1 >= nb ? 0 : b0 + 1;
      if (b0 < 0) b0 += nb;
      const Spread sx = xs_[size_t(x)];
      const float v00 = mag * sy.w0 * sx.w0, v01 = mag * sy.w0 * sx.w1;
      const float v10 = mag * sy.w1 * sx.w0, v11 = mag * sy.w1 * sx.w1;
      float* a = h0 + sx.c0 * nb;
      float* c = h0 + sx.c1 * nb;
      float* d = h1 + sx.c0 * nb;
      float* e = h1 + sx.c1 * nb;
      a[b0] += v00 * wb0, a[b1] += v00 * wb1;
      c[b0] += v01 * wb0, c[b1] += v01 * wb1;
      d[b0] += v10 * wb0, d[b1] += v10 * wb1;
      e[b0] += v11 * wb0, e[b1] += v11 * wb1;
    }
  }
}

// Each cell normalised by the gradient energy of its 3x3 block, so a change of contrast or
// light leaves the bins as they were; then clipped, so one strong edge cannot dominate.
void CellFeatures::normalise(int cw, int ch, std::vector<cv::Mat>& out) {
  constexpr int nb = kOrientations;
  energy_.create(ch, cw, CV_32F);
  for (int y = 0; y < ch; ++y) {
    const float* h = hist_.ptr<float>(y);
    float* e = energy_.ptr<float>(y);
    for (int x = 0; x < cw; ++x, h += nb) {
      float s = 0;
      for (int k = 0; k < nb; ++k) s += h[k] * h[k];
      e[x] = s;
    }
  }
  float* bin_rows[kOrientations];
  for (int y = 0; y < ch; ++y) {
    const float* h = hist_.ptr<float>(y);
    for (int k = 0; k < nb; ++k) bin_rows[k] = out[size_t(k)].ptr<float>(y);
    const int j0 = std::max(0, y - 1), j1 = std::min(ch - 1, y + 1);
    for (int x = 0; x < cw; ++x, h += nb) {
      const int i0 = std::max(0, x - 1), i1 = std::min(cw - 1, x + 1);
      float sum = 0;
      for (int j = j0; j <= j1; ++j) {
        const float* e = energy_.ptr<float>(j);
        for (int i = i0; i <= i1; ++i) sum += e[i];
      }
      const float n = float((j1 - j0 + 1) * (i1 - i0 + 1));
      const float norm = 1.0f / std::sqrt(sum / n + 1e-4f);
      for (int k = 0; k < nb; ++k) bin_rows[k][x] = std::min(float(kClip), h[k] * norm);
    }
  }
}

// The mean intensity and colours of each cell, centred on zero.
// A row of cells at a time, a pixel row after another: each cell's gray sum keeps its
// order (rows, then columns), and the colour sums are integers, the same in any order.
void CellFeatures::meansAndColours(const cv::Mat& patch, int cell, bool colour,
                                   std::vector<cv::Mat>& out) {
  constexpr int nb = kOrientations;
  const int cw = patch.cols / cell, ch = patch.rows / cell;
  const float area = 1.0f / float(cell * cell);
  gray_sums_.resize(size_t(cw));
  colour_sums_.resize(size_t(2 * cw));
  for (int y = 0; y < ch; ++y) {
    std::fill(gray_sums_.begin(), gray_sums_.end(), 0.0f);
    std::fill(colour_sums_.begin(), colour_sums_.end(), 0);
    for (int j = 0; j < cell; ++j) {
      const float* gr = gray_.ptr<float>(y * cell + j);
      for (int x = 0; x < cw; ++x, gr += cell) {
        float g = gray_sums_[size_t(x)];
        for (int i = 0; i < cell; ++i) g += gr[i];
        gray_sums_[size_t(x)] = g;
      }
      if (!colour) continue;
      const uint8_t* p = patch.ptr<uint8_t>(y * cell + j);
      int* sums = colour_sums_.data();
      for (int x = 0; x < cw; ++x, sums += 2)
        for (int i = 0; i < cell; ++i, p += 3) {
          sums[0] += p[2] - p[1];                // red - green
          sums[1] += p[2] + p[1] - 2 * p[0];     // twice yellow - blue
        }
    }
    float* gi = out[size_t(nb)].ptr<float>(y);
    for (int x = 0; x < cw; ++x) gi[x] = gray_sums_[size_t(x)] * area - 0.5f;
    if (!colour) continue;
    float* rgi = out[size_t(nb) + 1].ptr<float>(y);
    float* ybi = out[size_t(nb) + 2].ptr<float>(y);
    for (int x = 0; x < cw; ++x) {
      rgi[x] = float(colour_sums_[size_t(2 * x)]) * area / 255.0f;
      ybi[x] = 0.5f * float(colour_sums_[size_t(2 * x + 1)]) * area / 255.0f;
    }
  }
}

bool hasColour(const cv::Mat& frame, const cv::Rect& region) {
  CV_Assert(frame.type() == CV_8UC3);
  const cv::Rect r = region & cv::Rect(0, 0, frame.cols, frame.rows);
  for (int y = r.y; y < r.y + r.height; ++y) {
    const uint8_t* p = frame.ptr<uint8_t>(y) + 3 * r.x;
    for (int x = 0; x < r.width; ++x, p += 3)
      if (std::abs(p[0] - p[1]) > 2 || std::abs(p[1] - p[2]) > 2) return true;
  }
  return false;
}

}  // namespace swarmtrack
