// The visual process of a ragdoll particle (thesis 5.4.2): colour templates of a fixed size,
// searched by SSD in a window three times as large, both resampled from the frame so a search
// costs the same at every patch scale.
#pragma once

#include <opencv2/core.hpp>

#include "swarmtrack/square_sampler.h"
#include "swarmtrack/ssd_search.h"

namespace swarmtrack {

// A square patch of side `side` (frame pixels) centred at `centre`, resampled to size x size.
// Parts outside the frame repeat the border. The sampler's buffers are reused.
void samplePatch(const cv::Mat& frame, cv::Point2d centre, double side, int size, cv::Mat& out,
                 SquareSampler& sampler);
void samplePatch(const cv::Mat& frame, cv::Point2d centre, double side, int size, cv::Mat& out);

struct SearchWindow {
  cv::Mat pixels;      // (factor * template) pixels square, 8-bit BGR
  cv::Point2d origin;  // frame position of the window's top-left corner
  double scale = 1.0;  // frame pixels per window pixel
  SquareSampler sampler;
  SsdSearch search;  // prepared once per extract, for all the templates matched in it
  // Fills the window around `centre` for patches of `side` pixels.
  void extract(const cv::Mat& frame, cv::Point2d centre, double side, int template_size,
               int factor);
  // The SSD surface of `templ` over the window (see ssdSurface).
  void ssd(const cv::Mat& templ, cv::Mat& surface);
  // Frame position of the centre of a `templ`-sized patch whose top-left corner is at `q`
  // (window pixels, sub-pixel allowed).
  cv::Point2d toFrame(cv::Point2d q, cv::Size templ) const {
    return origin + scale * cv::Point2d(q.x + templ.width / 2.0, q.y + templ.height / 2.0);
  }
};

struct Match {
  cv::Point2d at;      // frame position of the matched template's centre
  double m1 = 0.0;     // global minimum (mean squared difference per channel value)
  double m2 = 0.0;     // second-best local minimum (context), or the surface maximum
  cv::Point2d at2{-1, -1};  // frame position of that second minimum (x < 0: none)
};

// Two best minima of an SSD surface: the global one (with its location) and the best other
// local minimum farther than `exclusion` pixels from it.
void twoBestMinima(const cv::Mat& surface, cv::Point* at, double* m1, double* m2,
                   int exclusion = 2, cv::Point* at2 = nullptr);

// The SSD of `templ` at every position of `image` (both 8-bit, continuous, same channels),
// divided by the template's values: what cv::matchTemplate(TM_SQDIFF) gives, computed by
// SsdSearch because at these sizes (33x33 against 11x11) it costs a fraction as much
// (BM_SsdSurface in bench/micro.cpp). One call, one window: a SearchWindow's ssd() prepares
// its window once for all its templates, and allocates nothing once its buffers have grown.
void ssdSurface(const cv::Mat& image, const cv::Mat& templ, cv::Mat& surface);

// The minimum `at` of a surface refined to sub-pixel precision: a parabola through it and its
// two neighbours along each axis (no refinement along an axis where it lies on the edge).
cv::Point2d subPixelMinimum(const cv::Mat& surface, cv::Point at);

// Matches one template in a window by SSD, with a sub-pixel refinement of the minimum.
Match matchTemplate(SearchWindow& window, const cv::Mat& view, cv::Mat& surface);
// The match that `surface` (the SSD surface of a template of `view` size over `window`)
// holds: what matchTemplate() gives once the surface is computed.
Match matchOnSurface(const SearchWindow& window, const cv::Mat& surface, cv::Size view);

// Matching quality in 0..1 from an SSD minimum (1 for a perfect match, 0.5 at an RMS
// difference of 20 levels).
inline double matchQuality(double m) { return 1.0 / (1.0 + m / 400.0); }

}  // namespace swarmtrack
