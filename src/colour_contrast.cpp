#include "swarmtrack/colour_contrast.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace swarmtrack {

namespace {
cv::Mat histogram(const cv::Mat& frame, const cv::Mat& mask, int bins) {
  const int channels[] = {0, 1, 2}, sizes[] = {bins, bins, bins};
  const float range[] = {0, 256};
  const float* ranges[] = {range, range, range};
  cv::Mat h;
  cv::calcHist(&frame, 1, channels, mask, h, 3, sizes, ranges);
  const double total = cv::sum(h)[0];
  if (total > 0) h /= total;
  return h;
}

// Where each level of a channel falls between the bin centres (16, 48, ..., 240 for 8 bins):
// the lower centre's bin and the share of the upper one; beyond the end centres it holds
// there. Worked out once for the 256 levels: every pixel of a box and its ring asks, and a
// detector's restarts ask on every round.
struct ChannelSplit {
  int lo[256];
  double t[256];
  int bins;
  explicit ChannelSplit(int n) : bins(n) {
    const double width = 256.0 / bins;  // levels per bin
    for (int v = 0; v < 256; ++v) {
      const double u = std::clamp((v - width / 2) / width, 0.0, double(bins - 1));
      lo[v] = std::min(int(u), bins - 2);
      t[v] = u - lo[v];
    }
  }
};

// The 8 bin centres around a colour, as flat indices into a bins^3 table, with their
// trilinear weights.
struct Corners {
  int index[8];
  double weight[8];
};
Corners cornersOf(const cv::Vec3b& c, const ChannelSplit& split) {
  const int bins = split.bins;
  const int lo[3] = {split.lo[c[0]], split.lo[c[1]], split.lo[c[2]]};
  const double t[3] = {split.t[c[0]], split.t[c[1]], split.t[c[2]]};
  Corners out;
  for (int corner = 0; corner < 8; ++corner) {
    int i[3];
    double w = 1.0;
    for (int k = 0; k < 3; ++k) {
      const int up = (corner >> k) & 1;
      i[k] = lo[k] + up;
      w *= up ? t[k] : 1.0 - t[k];
    }
    out.index[corner] = (i[0] * bins + i[1]) * bins + i[2];
    out.weight[corner] = w;
  }
  return out;
}

// Every pixel of `image` votes into the bins around its colour, of `in` where `inside(x, y)`
// and of `out` elsewhere; each as a density (summing to 1), its storage kept. One pass for
// both.
template <class Inside>
void softDensities(const cv::Mat& image, const ChannelSplit& split, Inside inside,
                   std::vector<double>& in, std::vector<double>& out) {
  const size_t cells = size_t(split.bins) * split.bins * split.bins;
  in.assign(cells, 0.0);
  out.assign(cells, 0.0);
  double total_in = 0.0, total_out = 0.0;
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* row = image.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image.cols; ++x) {
      const bool is_in = inside(x, y);
      std::vector<double>& d = is_in ? in : out;
      const Corners c = cornersOf(row[x], split);
      for (int k = 0; k < 8; ++k) d[size_t(c.index[k])] += c.weight[k];
      (is_in ? total_in : total_out) += 1.0;
    }
  }
  if (total_in > 0)
    for (double& v : in) v /= total_in;
  if (total_out > 0)
    for (double& v : out) v /= total_out;
}

const ChannelSplit& splitOf8() {
  static const ChannelSplit split(8);
  return split;
}
}  // namespace

void ColourContrast::build(const cv::Mat& frame, const cv::Rect& box, double ring) {
  const cv::Rect all(0, 0, frame.cols, frame.rows);
  const int dx = int(box.width * ring + 0.5), dy = int(box.height * ring + 0.5);
  const cv::Rect outer = cv::Rect(box.x - dx, box.y - dy, box.width + 2 * dx,
                                  box.height + 2 * dy) & all;
  const cv::Rect inner = box & all;
  // Masks over the outer rectangle only: the histograms read nothing else.
  cv::Mat object_mask(outer.size(), CV_8U, cv::Scalar(0));
  object_mask(inner - outer.tl()).setTo(255);
  const cv::Mat context_mask = 255 - object_mask;
  const cv::Mat object = histogram(frame(outer), object_mask, kBins);
  const cv::Mat context = histogram(frame(outer), context_mask, kBins);
  // P(object | colour) per bin; 0.5 where neither has the colour.
  const cv::Mat both = object + context;
  cv::divide(object, both, ratio_);
  ratio_.setTo(0.5, both == 0);

  const cv::Rect in = inner - outer.tl();
  const auto inBox = [&](int x, int y) { return in.contains({x, y}); };
  static_assert(kBins == 8);
  softDensities(frame(outer), splitOf8(), inBox, soft_object_, soft_context_);
}

void ColourContrast::patchObjectness(const cv::Mat& image, cv::Size patch, cv::Mat& out,
                                     cv::Mat& pixels, cv::Mat& sums) const {
  CV_Assert(image.type() == CV_8UC3 && patch.width <= image.cols && patch.height <= image.rows);
  pixels.create(image.size(), CV_32F);
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* in = image.ptr<cv::Vec3b>(y);
    float* o = pixels.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x) o[x] = float(objectness(in[x]));
  }
  // Patch sums from the integral image, into kept buffers: nothing is allocated per frame
  // (tests/test_allocations.cpp). sums(y, x) is the sum above and left of (x, y).
  cv::integral(pixels, sums, CV_64F);
  out.create(image.rows - patch.height + 1, image.cols - patch.width + 1, CV_32F);
  const double area = double(patch.area());
  for (int y = 0; y < out.rows; ++y) {
    const double* top = sums.ptr<double>(y);
    const double* bottom = sums.ptr<double>(y + patch.height);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x)
      o[x] = float((bottom[x + patch.width] - bottom[x] - top[x + patch.width] + top[x]) / area);
  }
}

double ColourContrast::objectness(const cv::Vec3b& c) const {
  if (ratio_.empty()) return 0.5;
  constexpr int shift = 8 - 3;  // 256 / kBins = 32 = 2^5
  static_assert(256 >> shift == kBins);
  const int i[] = {c[0] >> shift, c[1] >> shift, c[2] >> shift};
  return ratio_.at<float>(i);
}

double ColourContrast::smoothObjectness(const cv::Vec3b& colour) const {
  if (soft_object_.empty()) return 0.5;
  const Corners c = cornersOf(colour, splitOf8());
  double object = 0.0, context = 0.0;
  for (int k = 0; k < 8; ++k) {
    object += c.weight[k] * soft_object_[size_t(c.index[k])];
    context += c.weight[k] * soft_context_[size_t(c.index[k])];
  }
  // A pseudo-count at even odds: a colour neither side has is 0.5, approached continuously.
  return (object + 0.5 * kPrior) / (object + context + kPrior);
}

}  // namespace swarmtrack
