#include "synthetic_scene.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace swarmtrack {

namespace {
// Smooth random texture: coloured blobs over a base colour, blurred a little.
cv::Mat texture(cv::Size size, cv::Scalar base, cv::Scalar spread, int blobs, cv::RNG& rng) {
  cv::Mat img(size, CV_8UC3, base);
  for (int i = 0; i < blobs; ++i) {
    cv::Scalar c(base[0] + rng.uniform(-spread[0], spread[0]),
                 base[1] + rng.uniform(-spread[1], spread[1]),
                 base[2] + rng.uniform(-spread[2], spread[2]));
    const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const int r = rng.uniform(2, std::max(3, std::min(size.width, size.height) / 6));
    cv::circle(img, centre, r, c, cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(img, img, {3, 3}, 0);
  return img;
}
}  // namespace

SyntheticScene::SyntheticScene(cv::Size frame, cv::Size object, unsigned seed) : seed_(seed) {
  // Greens and blues behind; warm reds and yellows on the object, which does not depend on
  // the frame size (so the same target can be tracked in frames of every size).
  cv::RNG object_rng(seed);
  object_ = texture(object, {40, 120, 220}, {30, 70, 30}, object.area() / 40, object_rng);
  cv::RNG background_rng(seed * 2654435761u + 1u);
  background_ = texture(frame, {120, 140, 60}, {60, 50, 40}, frame.area() / 150, background_rng);
}

cv::Size2d SyntheticScene::objectSize(int frame) const {
  // Deformation: the object breathes, wider while shorter, keeping its texture.
  const double k = deformation_ * std::sin(frame * 0.05);
  const double zoom = std::exp(zoom_amplitude_ * std::sin(2.0 * M_PI * frame / zoom_period_));
  return {object_.cols * (1.0 + k) * zoom, object_.rows * (1.0 - k) * zoom};
}

cv::Rect2d SyntheticScene::box(int frame) const {
  const double t = frame * speed_;
  const cv::Size f = background_.size(), o = object_.size();
  // A Lissajous path over most of the frame, at up to about 3 pixels per frame.
  const double largest = (1 + deformation_) * std::exp(zoom_amplitude_);  // stays in the frame
  const double ax = (f.width - o.width * largest) * 0.4;
  const double ay = (f.height - o.height * largest) * 0.4;
  const double cx = f.width / 2.0 + ax * std::sin(t * 0.021);
  const double cy = f.height / 2.0 + ay * std::sin(t * 0.033 + 0.7);
  const cv::Size2d size = objectSize(frame);
  return {cx - size.width / 2.0, cy - size.height / 2.0, size.width, size.height};
}

void SyntheticScene::render(int t, cv::Mat& frame) const {
  background_.copyTo(frame);
  if (visible(t)) {
    const cv::Rect2d b = box(t);
    const cv::Rect r = cv::Rect(int(std::lround(b.x)), int(std::lround(b.y)),
                                int(std::lround(b.width)), int(std::lround(b.height))) &
                       cv::Rect(0, 0, frame.cols, frame.rows);
    if (r.size() == object_.size())
      object_.copyTo(frame(r));
    else if (!r.empty())
      cv::resize(object_, frame(r), r.size(), 0, 0, cv::INTER_LINEAR);
    if (t >= occlude_from_ && t < occlude_to_) {  // a bar of background over its left part
      const cv::Rect bar = cv::Rect(r.x, r.y, int(r.width * occlude_fraction_), r.height) &
                           cv::Rect(0, 0, frame.cols, frame.rows);
      background_(cv::Rect(0, 0, bar.width, bar.height)).copyTo(frame(bar));
    }
  }
  // Sensor noise, different on every frame but reproducible.
  addSensorNoise(frame, noise_, seed_ * 7919u + unsigned(t));
}

void addSensorNoise(cv::Mat& frame, double sigma, unsigned seed) {
  if (sigma <= 0.0) return;
  cv::RNG rng(seed);
  cv::Mat noise(frame.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat sum;
  frame.convertTo(sum, CV_16SC3);
  sum += noise;
  sum.convertTo(frame, CV_8UC3);
}

}  // namespace swarmtrack
