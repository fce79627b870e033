// The target's first look (issue 17), at two resolutions, and what is done with it: checked
// at the tracker's box, as evidence of being on the target that the background cannot fake,
// and searched for over the whole frame while the track is lost (re-acquisition), coarse to
// fine, one tile per frame. A search takes a place only where the look answers clearly better
// than anything the first frame's background did, so it does not jump onto background.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "swarmtrack/aperture.h"
#include "swarmtrack/kept_buffer.h"
#include "swarmtrack/ncc_surface.h"
#include "swarmtrack/square_sampler.h"

namespace swarmtrack {

class FirstLook {
 public:
  // Learns the target's first look in `box` of `frame` (8-bit BGR, read whole), and how well
  // the best look-alike elsewhere in that frame answers it: the level a find has to beat.
  // `keep_level`: a new look of the same target (a detection that restarts its track): the
  // level learnt before stays, and the frame is not searched again.
  void learn(const cv::Mat& frame, const cv::Rect2d& box, bool keep_level = false);
  bool ready() const { return !coarse_.empty(); }
  // Whether the look is of stripes, and which way (learnt with it): a move onto a place the
  // look chose keeps only its part across them (aperture.h).
  const Aperture& aperture() const { return aperture_; }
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

  // How well the first look answers at `box` (normalised cross-correlation at its best place
  // within two coarse pixels), as evidence 0..1 of being on the target.
  double evidence(const cv::Mat& frame, const cv::Rect2d& box);

  struct Candidate {
    double score = -1.0;  // normalised cross-correlation; -1: nowhere to look
    cv::Point2d centre;   // frame pixels
  };
  // How well the fine look, at `box`'s zoom of the first size, answers at its best place
  // within two coarse pixels of `box`'s centre (to a fraction of a pixel), and where that is.
  // `aligned`: the answer of the look placed there exactly, as sizes and levels must be
  // compared (fineCheck); otherwise the best of its whole-cell places, which costs less.
  Candidate answer(const cv::Mat& frame, const cv::Rect2d& box, bool aligned = true);

  // The level a find must reach (normalised cross-correlation of the fine look).
  double fineLevel() const { return fine_level_; }
  // Whether the look answers at `box` as well as a search's find must: the target is there.
  bool confirms(const cv::Mat& frame, const cv::Rect2d& box) {
    return ready() && answer(frame, box).score >= fine_level_;
  }

  // A recent look beside the first: the fine look taken again at `box` of `frame`, where the
  // target is followed surely now: the first look's shape at the box's size, around its
  // centre (so that recalls() reads the same), at the fine look's size (allocated once after
  // each learn(), then reused). Not taken where that shape reaches past the frame.
  void remember(const cv::Mat& frame, const cv::Rect2d& box);
  // Whether the recent look answers at `box` better than the first frame's best look-alike
  // answered the first look (and at least 0.6): after a flush, the target is still where it
  // was, though it may no longer look like its first frame. One place is checked, not a
  // whole frame, so it needs none of the margin a find must clear. False before remember().
  bool recalls(const cv::Mat& frame, const cv::Rect2d& box);
  // After a flush that left the target a little way from `box` (a short seek, or a stream
  // that jumped a few frames): where the first or the recent look answers best within one
  // box of `box` each way, if that is better than the first frame's best look-alike answered
  // (recalls()' level; that look-alike was searched for beyond the same distance).
  std::optional<cv::Rect2d> near(const cv::Mat& frame, const cv::Rect2d& box);
  // What near() reads of a frame of `frame_size`.
  cv::Rect nearArea(const cv::Size& frame_size, const cv::Rect2d& box) const;

 private:
  // How well the coarse look answers at every place of `area` of `frame`, at `zoom` of the
  // first size; places centred in `skip` (frame pixels), or on the stripes of `stripes_of` (a
  // look of stripes: Aperture::onStripesOf), do not count.
  void coarseSearch(const cv::Mat& frame, const cv::Rect& area, double zoom,
                    const cv::Rect2d& skip = {}, const cv::Rect2d* stripes_of = nullptr);
  // The best place of that answer not taken yet; it is taken.
  Candidate nextPeak(const cv::Rect& area);
  cv::Point2d centreOf(const cv::Rect& area, cv::Point at) const;
  void zoomLooks(double zoom);  // the coarse look at `zoom` of the first size, once per zoom
  // `area` of `frame` at `size`, area-averaged, in a view of `into`.
  cv::Mat shrink(const cv::Mat& frame, const cv::Rect2d& area, cv::Size size, KeptBuffer& into);
  // The fine look's best score within two coarse pixels of `near` (frame pixels), reading
  // only `within`, and where.
  Candidate fineCheck(const cv::Mat& frame, cv::Point2d near, double zoom, const cv::Rect& within,
                      bool aligned = true);
  // A box of `size` against the first box, as the looks compare them (clamped to the zooms
  // a look is tried at).
  double zoomOf(const cv::Size2d& size) const;
  // answer() for the fine look that `ncc` holds (the first or the recent one).
  Candidate answerOf(NccSurface& ncc, const cv::Mat& frame, const cv::Rect2d& box, bool aligned);
  // fineCheck() for the fine look that `ncc` holds.
  Candidate fineCheck(NccSurface& ncc, const cv::Mat& frame, cv::Point2d near, double zoom,
                      const cv::Rect& within, bool aligned);

  cv::Mat coarse_, fine_;           // the first look at the two resolutions
  Aperture aperture_;
  // Scratch, in buffers that stop growing (no allocation per frame once the largest sizes
  // were seen): the coarse look at this zoom, the shrunk area, the coarse and fine answers.
  cv::Mat coarse_zoomed_, response_;
  KeptBuffer zoomed_, small_;
  NccSurface coarse_ncc_, fine_ncc_;
  cv::Mat recent_;          // the recent look, at the fine look's size (empty: none yet)
  NccSurface recent_ncc_;
  SquareSampler sampler_;
  double looks_zoom_ = 0.0;  // the zoom of coarse_zoomed_
  cv::Size2d first_size_;
  double coarse_scale_ = 1.0, fine_scale_ = 1.0;  // of the frame, for each look
  double coarse_level_ = 1.0, fine_level_ = 1.0;
  double place_level_ = 1.0;  // the first frame's best look-alike's fine answer (at least 0.6)
  bool searching_ = false;
  cv::Point next_;       // where the tile of the next frame starts
  int sweep_ = 0;        // sweeps done: each tries the next zoom
  cv::Rect tile_;        // this frame's tile, chosen by plan()
  double zoom_ = 1.0;    // this frame's size against the first
};

}  // namespace swarmtrack
