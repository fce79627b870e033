#include "swarmtrack/pheromone_map.h"

#include <algorithm>
#include <cmath>

namespace swarmtrack {

void PheromoneMap::reset(const cv::Size& size, double evaporation) {
  value_.create(size, CV_32F);
  stamp_.create(size, CV_32S);
  value_.setTo(0.0f);
  stamp_.setTo(0);
  now_ = 0;
  setEvaporation(evaporation);
}

float PheromoneMap::decayed(int x, int y) const {
  const int age = now_ - stamp_.at<int>(y, x);
  const float v = value_.at<float>(y, x);
  return age == 0 || v == 0.0f ? v : float(v * std::pow(keep_, age));
}

float PheromoneMap::at(int x, int y) const { return decayed(x, y); }

void PheromoneMap::deposit(int x, int y, double amount) {
  if (x < 0 || y < 0 || x >= value_.cols || y >= value_.rows) return;
  value_.at<float>(y, x) = std::min(1.0f, decayed(x, y) + float(amount));
  stamp_.at<int>(y, x) = now_;
}

}  // namespace swarmtrack
