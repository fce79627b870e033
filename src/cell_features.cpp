#include "swarmtrack/cell_features.h"

#include <algorithm>
#include <cmath>

namespace swarmtrack {

namespace {
constexpr float kPi = 3.14159265358979f;
}

void CellFeatures::compute(const cv::Mat& patch, int cell, bool colour,
                           std::vector<cv::Mat>& out) {
  CV_Assert(patch.type() == CV_8UC3 && cell > 0 && patch.cols % cell == 0 &&
            patch.rows % cell == 0);
  const int cw = patch.cols / cell, ch = patch.rows / cell, nb = kOrientations;
  out.resize(size_t(channels(colour)));
  for (auto& m : out) {
    m.create(ch, cw, CV_32F);
    m.setTo(0);
  }
  gray_.create(patch.size(), CV_32F);
  for (int y = 0; y < patch.rows; ++y) {
    const uint8_t* p = patch.ptr<uint8_t>(y);
    float* g = gray_.ptr<float>(y);
    for (int x = 0; x < patch.cols; ++x, p += 3)
      g[x] = (0.114f * p[0] + 0.587f * p[1] + 0.299f * p[2]) / 255.0f;
  }
  hist_.create(ch, cw * nb, CV_32F);
  hist_.setTo(0);
  // Every pixel votes its gradient magnitude into the two nearest orientations and, spread
  // bilinearly, into the four nearest cells: a shift of a pixel changes the cells smoothly.
  const float inv_cell = 1.0f / float(cell);
  for (int y = 0; y < patch.rows; ++y) {
    const float* up = gray_.ptr<float>(std::max(0, y - 1));
    const float* row = gray_.ptr<float>(y);
    const float* down = gray_.ptr<float>(std::min(patch.rows - 1, y + 1));
    const float cy = (y + 0.5f) * inv_cell - 0.5f;
    const int y0 = int(std::floor(cy));
    const float wy1 = cy - float(y0), wy0 = 1.0f - wy1;
    for (int x = 0; x < patch.cols; ++x) {
      const float dx = row[std::min(patch.cols - 1, x + 1)] - row[std::max(0, x - 1)];
      const float dy = down[x] - up[x];
      const float mag = std::sqrt(dx * dx + dy * dy);
      if (mag < 1e-6f) continue;
      float angle = cv::fastAtan2(dy, dx) * (kPi / 180.0f);  // 0..2 pi
      if (angle >= kPi) angle -= kPi;                          // unsigned: 0..pi
      const float b = angle / kPi * nb - 0.5f;
      int b0 = int(std::floor(b));
      const float wb1 = b - float(b0), wb0 = 1.0f - wb1;
      const int b1 = (b0 + 1) % nb;
      b0 = (b0 + nb) % nb;
      const float cx = (x + 0.5f) * inv_cell - 0.5f;
      const int x0 = int(std::floor(cx));
      const float wx1 = cx - float(x0), wx0 = 1.0f - wx1;
      for (int j = 0; j < 2; ++j) {
        const int yy = y0 + j;
        if (yy < 0 || yy >= ch) continue;
        float* h = hist_.ptr<float>(yy);
        const float wy = mag * (j ? wy1 : wy0);
        for (int i = 0; i < 2; ++i) {
          const int xx = x0 + i;
          if (xx < 0 || xx >= cw) continue;
          const float w = wy * (i ? wx1 : wx0);
          h[xx * nb + b0] += w * wb0;
          h[xx * nb + b1] += w * wb1;
        }
      }
    }
  }
  energy_.create(ch, cw, CV_32F);
  for (int y = 0; y < ch; ++y) {
    const float* h = hist_.ptr<float>(y);
    float* e = energy_.ptr<float>(y);
    for (int x = 0; x < cw; ++x) {
      float s = 0;
      for (int k = 0; k < nb; ++k) s += h[x * nb + k] * h[x * nb + k];
      e[x] = s;
    }
  }
  // Each cell normalised by the gradient energy of its 3x3 block, so a change of contrast or
  // light leaves the bins as they were; then clipped, so one strong edge cannot dominate.
  for (int y = 0; y < ch; ++y) {
    const float* h = hist_.ptr<float>(y);
    for (int x = 0; x < cw; ++x) {
      float sum = 0;
      int n = 0;
      for (int j = std::max(0, y - 1); j <= std::min(ch - 1, y + 1); ++j)
        for (int i = std::max(0, x - 1); i <= std::min(cw - 1, x + 1); ++i, ++n)
          sum += energy_.at<float>(j, i);
      const float norm = 1.0f / std::sqrt(sum / float(n) + 1e-4f);
      for (int k = 0; k < nb; ++k)
        out[size_t(k)].at<float>(y, x) = std::min(float(kClip), h[x * nb + k] * norm);
    }
  }
  // The mean intensity and colours of each cell, centred on zero.
  const float area = 1.0f / float(cell * cell);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      float g = 0, rg = 0, yb = 0;
      for (int j = 0; j < cell; ++j) {
        const float* gr = gray_.ptr<float>(y * cell + j) + x * cell;
        const uint8_t* p = patch.ptr<uint8_t>(y * cell + j) + 3 * x * cell;
        for (int i = 0; i < cell; ++i, p += 3) {
          g += gr[i];
          if (colour) {
            rg += float(p[2]) - float(p[1]);
            yb += 0.5f * (float(p[2]) + float(p[1])) - float(p[0]);
          }
        }
      }
      out[nb].at<float>(y, x) = g * area - 0.5f;
      if (colour) {
        out[nb + 1].at<float>(y, x) = rg * area / 255.0f;
        out[nb + 2].at<float>(y, x) = yb * area / 255.0f;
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
