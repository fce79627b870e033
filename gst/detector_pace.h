// Which frames were a detector's runs (roi-from): a run that found nothing leaves no meta, so
// the frames between runs are told from the detector's pace, set (detection-interval) or
// inferred from the frames that carry detections. Plain C++, without GStreamer.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace swarmtrack {

class DetectorPace {
 public:
  // The stream starts again (flush, new stream, READY): frames are counted from 0, and an
  // inferred pace is learnt again.
  void restart();
  // The next frame, which carries detections or not, given the interval the user set (0:
  // infer it). Whether it is a detection round: it carries detections, or the detector ran on
  // it (every interval() frames from the last frame that carried some).
  bool next(bool carries, unsigned set_interval);
  // The detector's interval: the one set, or the smallest gap between the last kGaps + 1
  // frames that carried detections that was seen twice (any, until one was; 0 until two
  // frames carried some: only frames carrying them are rounds).
  unsigned interval() const { return interval_; }
  static constexpr size_t kGaps = 8;

 private:
  uint64_t frame_ = 0;
  int64_t last_ = -1;  // the last frame that carried detections
  std::array<uint64_t, kGaps> gaps_{};
  size_t gaps_seen_ = 0;
  unsigned interval_ = 0;
};

}  // namespace swarmtrack
