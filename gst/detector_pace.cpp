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
  const size_t n = std::min(gaps_seen_, kGaps);
  interval_ = n ? unsigned(*std::min_element(gaps_.begin(), gaps_.begin() + long(n))) : 0;
  return carries || (interval_ > 0 && (frame - uint64_t(last_)) % interval_ == 0);
}

}  // namespace swarmtrack
