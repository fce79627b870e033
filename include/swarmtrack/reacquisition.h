// Re-acquisition (issue 17): while a track is lost, a search beyond the tracker's own window
// for the target's first look, over the whole frame, coarse to fine, one tile per
// frame so that a lost target reads no more of the picture than a tracked one. It accepts a
// place only where the first look answers clearly better than anything the first frame's
// background did, so it does not jump onto background.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

namespace swarmtrack {

class Reacquisition {
 public:
  // Learns the target's first look in `box` of `frame` (8-bit BGR, read whole), and how well
  // the best look-alike elsewhere in that frame answers it: the level a find has to beat.
  void learn(const cv::Mat& frame, const cv::Rect2d& box);
  bool ready() const { return !coarse_.empty(); }
  // Forgets the sweep in progress (the track is followed again).
  void stop() { searching_ = false; }

  // Chooses the tile of this frame the search will read, given what the tracker itself reads
  // (`tracked`) and the tracker's box size now: four targets each way, but no more pixels
  // than the tracker reads or 256 x 256 (whichever is more), and never less than two targets
  // each way. Empty when it is not searching.
  cv::Rect plan(const cv::Size& frame_size, const cv::Rect& tracked, const cv::Size2d& size);
  // After the tracker's step on `frame`: while `lost`, searches the tile chosen for this
  // frame; the target's box if found there.
  std::optional<cv::Rect2d> step(const cv::Mat& frame, bool lost);

  // The levels a find must reach (normalised cross-correlation, coarse and fine).
  double coarseLevel() const { return coarse_level_; }
  double fineLevel() const { return fine_level_; }

 private:
  struct Candidate {
    double score = -1.0;
    cv::Point2d centre;  // frame pixels
  };
  // How well the coarse look answers at every place of `area` of `frame`, at `zoom` of the
  // first size; places centred in `skip` (frame pixels) do not count.
  void coarseSearch(const cv::Mat& frame, const cv::Rect& area, double zoom,
                    const cv::Rect2d& skip = {});
  // The best place of that answer not taken yet; it is taken.
  Candidate nextPeak(const cv::Rect& area);
  cv::Point2d centreOf(const cv::Rect& area, cv::Point at) const;
  void zoomLooks(double zoom);
  void shrink(const cv::Mat& src, cv::Mat& dst, cv::Size size);  // to `size`, anti-aliased  // the looks at `zoom` of the first size, made once per zoom
  // The fine look's best score near `near` (frame pixels), and where.
  Candidate fineCheck(const cv::Mat& frame, cv::Point2d near, double zoom);

  cv::Mat coarse_, fine_;           // the first look at the two resolutions
  cv::Mat coarse_zoomed_, fine_zoomed_, small_, response_, fine_response_;  // scratch
  cv::Mat halves_[2];  // shrink()'s
  double looks_zoom_ = 0.0;  // the zoom of coarse_zoomed_ and fine_zoomed_
  cv::Size2d first_size_;
  double coarse_scale_ = 1.0, fine_scale_ = 1.0;  // of the frame, for each look
  double coarse_level_ = 1.0, fine_level_ = 1.0;
  bool searching_ = false;
  cv::Point next_;       // where the tile of the next frame starts
  int sweep_ = 0;        // sweeps done: each tries the next zoom
  cv::Rect tile_;        // this frame's tile, chosen by plan()
  double zoom_ = 1.0;    // this frame's size against the first
};

}  // namespace swarmtrack
