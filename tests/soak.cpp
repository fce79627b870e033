// Soak run of one element: N frames at 640x480 through a GstHarness, the target moving, leaving
// the picture and coming back. Fails (exit 1) on NaN, on a box outside the frame, or when the
// heap in use grows after the warm-up: by more than a few bytes per frame (the least-squares
// slope of the heap over the frames, so a GstStructure leaked a frame shows) or by more than
// 1 MiB in all. Usage: swarmtrack-soak ELEMENT [FRAMES]
#include <malloc.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "gst_test_support.h"
#include "synthetic_scene.h"

using namespace swarmtrack;
using namespace swarmtrack::test;

namespace {

// Bytes malloc has handed out and not got back: small chunks in every arena, and the large
// ones it maps on their own.
size_t heapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

// Least-squares slope of y over x, fed one point at a time.
class Slope {
 public:
  void add(double x, double y) {
    ++n_, sx_ += x, sy_ += y, sxx_ += x * x, sxy_ += x * y;
  }
  double value() const {
    const double d = n_ * sxx_ - sx_ * sx_;
    return d > 0 ? (n_ * sxy_ - sx_ * sy_) / d : 0.0;
  }

 private:
  double n_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, sxy_ = 0;
};

// A leak of a small allocation per frame (a GstStructure is about 460 bytes) is far above
// this; the bounded things that still settle after the warm-up (trails, view banks) are below.
constexpr double kMaxBytesPerFrame = 8.0;

size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * size_t(sysconf(_SC_PAGESIZE));
}

double mib(double bytes) { return bytes / (1024.0 * 1024.0); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s ELEMENT [FRAMES]\n", argv[0]);
    return 2;
  }
  const std::string element = argv[1];
  const long frames = argc > 2 ? std::atol(argv[2]) : 100000;
  const long warm = std::min(1000L, frames / 4);
  registerElements();
  GstHarness* h = gst_harness_new(element.c_str());
  if (!h) return 2;
  gst_util_set_object_arg(G_OBJECT(h->element), "draw", "box+particles+trails");

  // The frames are the left 640 columns of a 960-wide scene: about a third of the time the
  // object is wholly outside them.
  SyntheticScene scene({960, 480}, {64, 64}, 5);
  scene.setNoise(0.0);
  const cv::Rect window(0, 0, 640, 480);
  const GstVideoInfo info = makeInfo(GST_VIDEO_FORMAT_BGR, window.width, window.height, false);
  gst_harness_set_src_caps_str(h, capsString(info).c_str());
  auto inView = [&](long t) {
    const cv::Rect2d b = scene.box(int(t));
    return (b & cv::Rect2d(window)).area() >= b.area() - 1e-6;
  };

  long bad = 0, tracked = 0, lost_frames = 0, away_frames = 0, retargets = 0;
  size_t heap_warm = 0, heap_max = 0, rss_warm = 0, rss_max = 0;
  Slope growth;
  bool was_in_view = false, lost = false;
  cv::Mat bgr;
  for (long t = 0; t < frames; ++t) {
    // Like an application with a detector: when the object is back in full view and the
    // element says it is lost, the detector's box sets the target again.
    const bool in_view = inView(t);
    if (t == 0 || (in_view && !was_in_view && lost)) {
      const cv::Rect2d b = scene.box(int(t));
      g_signal_emit_by_name(h->element, "set-target", b.x, b.y, b.width, b.height);
      retargets += t > 0;
    }
    was_in_view = in_view;
    away_frames += (scene.box(int(t)) & cv::Rect2d(window)).area() < 1.0;

    scene.render(int(t), bgr);
    GstBuffer* out = gst_harness_push_and_pull(
        h, makeBuffer(bgr(window).clone(), info, GstClockTime(t) * GST_SECOND / 30));
    if (!out) {
      std::fprintf(stderr, "frame %ld: no buffer came out\n", t);
      return 1;
    }
    if (GstVideoRegionOfInterestMeta* roi = roiMeta(out)) {
      ++tracked;
      lost = roiParam(roi, "lost");
      lost_frames += lost;
      const bool inside = roi->x + roi->w <= guint(window.width) &&
                          roi->y + roi->h <= guint(window.height) && roi->w > 0 && roi->h > 0;
      bool finite = true;
      for (const char* f : {"confidence", "centre-x", "centre-y", "velocity-x", "velocity-y"})
        finite = finite && std::isfinite(roiParam(roi, f));
      if (GstSwarmtrackParticleMeta* pm = gst_buffer_get_swarmtrack_particle_meta(out))
        for (guint i = 0; i < pm->n_particles; ++i)
          finite = finite && std::isfinite(pm->particles[i].x) && std::isfinite(pm->particles[i].y);
      if (!inside || !finite) {
        if (bad++ < 10)
          std::fprintf(stderr, "frame %ld: %s box %u,%u %ux%u\n", t,
                       finite ? "outside" : "NaN in", roi->x, roi->y, roi->w, roi->h);
      }
    }
    gst_buffer_unref(out);
    if (t + 1 == warm) {
      heap_warm = heapInUse();
      rss_warm = residentBytes();
    }
    if (t + 1 >= warm) {
      const size_t heap = heapInUse();
      growth.add(double(t), double(heap));
      heap_max = std::max(heap_max, heap);
      rss_max = std::max(rss_max, residentBytes());
    }
  }
  const size_t heap_end = heapInUse(), rss_end = residentBytes();
  gst_harness_teardown(h);

  std::printf(
      "%s: %ld frames, %ld tracked, %ld bad, object away %ld frames, lost %ld frames, "
      "%ld re-targets\n"
      "heap in use after %ld frames %.2f MiB, at most %.2f MiB after, %.2f MiB at the end\n"
      "resident after %ld frames %.1f MiB, at most %.1f MiB after, %.1f MiB at the end\n"
      "heap growth after the warm-up %.2f bytes per frame (least squares)\n",
      element.c_str(), frames, tracked, bad, away_frames, lost_frames, retargets, warm,
      mib(heap_warm), mib(heap_max), mib(heap_end), warm, mib(rss_warm), mib(rss_max),
      mib(rss_end), growth.value());
  // Flat: no growth per frame after the warm-up, and no more than 1 MiB in all (a swarm
  // rebuilt at another particle count, trails, the view banks may shift a little).
  const bool flat = heap_max <= heap_warm + (1u << 20) && growth.value() <= kMaxBytesPerFrame;
  if (!flat)
    std::printf("FAIL: the heap grew by %.2f MiB, %.2f bytes per frame (at most %.0f)\n",
                mib(heap_max - heap_warm), growth.value(), kMaxBytesPerFrame);
  if (bad) std::printf("FAIL: %ld frames with NaN or boxes outside the frame\n", bad);
  if (tracked < frames / 2) std::printf("FAIL: tracked on only %ld frames\n", tracked);
  return flat && !bad && tracked >= frames / 2 ? 0 : 1;
}
