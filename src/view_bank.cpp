#include "swarmtrack/view_bank.h"

namespace swarmtrack {

void ViewBank::start(const cv::Mat& pixels, int now) {
  views_.clear();
  views_.reserve(size_t(capacity_));
  // Every later view's memory, now: a bank that fills while tracking allocates nothing.
  spare_.resize(size_t(capacity_ - 1));
  for (auto& m : spare_) m.create(pixels.size(), pixels.type());
  View v;
  pixels.copyTo(v.pixels);
  v.tp = 1;
  v.to = now;
  v.canonic = policy_ == UpdatePolicy::Canonic;
  views_.push_back(std::move(v));
}

void ViewBank::add(const cv::Mat& pixels, int now) {
  if (int(views_.size()) < capacity_) {
    View v;
    if (!spare_.empty()) {
      v.pixels = spare_.back();
      spare_.pop_back();
    }
    pixels.copyTo(v.pixels);
    v.to = now;
    views_.push_back(std::move(v));
    return;
  }
  int worst = -1;
  for (size_t i = 0; i < views_.size(); ++i) {
    if (views_[i].canonic) continue;
    if (worst < 0 || utility(views_[i], now) < utility(views_[worst], now)) worst = int(i);
  }
  if (worst < 0) return;  // only the canonic view, and no room: keep it
  // The new view takes the evicted one's slot (and its memory).
  View& v = views_[size_t(worst)];
  pixels.copyTo(v.pixels);
  v.tp = 0;
  v.to = now;
}

void ViewBank::use(size_t i, int now) {
  views_[i].tp++;
  views_[i].to = now;
}

}  // namespace swarmtrack
