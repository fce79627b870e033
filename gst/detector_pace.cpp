#include "detector_pace.h"

#include <algorithm>

namespace swarmtrack {

void DetectorPace::restart() { *this = DetectorPace(); }

bool DetectorPace::next(bool carries, unsigned set_interval) {
  const uint64_t frame = frame_++;
  if (carries) {
    if (last_ >= 0) gaps_[gaps_seen_++ % kGaps] = frame - uint64_t(last_);
    last_ = int64_t(frame);
  }
  if (set_interval > 0) {
    interval_ = set_interval;
    return carries || frame % set_interval == 0;
  }
  // A detector whose runs sometimes find nothing leaves gaps of several intervals; the
  // smallest of the last few gaps is one interval, and follows a detector that changes pace.
  // A gap seen once only (a frame dropped on the way) counts only while no gap was seen
  // twice.
  const size_t n = std::min(gaps_seen_, kGaps);
  uint64_t smallest = 0, smallest_twice = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint64_t g = gaps_[i];
    if (!smallest || g < smallest) smallest = g;
    if (std::count(gaps_.begin(), gaps_.begin() + long(n), g) >= 2 &&
        (!smallest_twice || g < smallest_twice))
      smallest_twice = g;
  }
  interval_ = unsigned(smallest_twice ? smallest_twice : smallest);
  return carries || (interval_ > 0 && (frame - uint64_t(last_)) % interval_ == 0);
}

}  // namespace swarmtrack
