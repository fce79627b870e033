// libFuzzer target: both cores fed random frames (size, content) and random boxes, as the
// element would call them (boxes clipped to the frame first).
#include <cstdint>
#include <cstring>

#include "swarmtrack/ragdoll_tracker.h"
#include "swarmtrack/swarm_tracker.h"

namespace {

struct Reader {
  const uint8_t* p;
  size_t n;
  uint8_t byte() { return n ? (--n, *p++) : 0; }
  int in(int lo, int hi) { return lo + byte() % (hi - lo + 1); }
};

template <class T>
void drive(T& tracker, Reader& r, const cv::Mat& frame) {
  const cv::Rect2d b = cv::Rect2d(r.in(-20, frame.cols), r.in(-20, frame.rows), r.in(0, 80),
                                  r.in(0, 80)) & cv::Rect2d(0, 0, frame.cols, frame.rows);
  if (b.width < 1 || b.height < 1) return;  // the element refuses these before the core
  tracker.init(frame, b);
  cv::Mat next = frame.clone();
  for (int k = r.in(1, 4); k > 0; --k) {
    cv::randu(next, 0, r.in(1, 255));
    const swarmtrack::Estimate e = tracker.update(next);
    const cv::Rect2d f(0, 0, frame.cols, frame.rows);
    if (!(e.confidence >= 0 && e.confidence <= 1) || (e.box & f) != e.box) abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader r{data, size};
  const int w = r.in(1, 96), h = r.in(1, 96);
  cv::Mat frame(h, w, CV_8UC3);
  for (int i = 0; i < int(frame.total() * 3); ++i) frame.data[i] = r.byte();
  cv::setRNGSeed(r.byte());
  swarmtrack::SwarmParams sp;
  sp.particles = r.in(1, 200);
  sp.scent = 1u + r.byte() % 15u;
  sp.intensity = r.byte() % 32u;
  sp.pyramid_levels = r.in(0, 3);
  swarmtrack::SwarmTracker swarm(sp);
  drive(swarm, r, frame);
  swarmtrack::RagdollParams rp;
  rp.layout = swarmtrack::Layout(r.in(0, 4));
  rp.update = swarmtrack::UpdatePolicy(r.in(0, 2));
  rp.mass = swarmtrack::MassPolicy(r.in(0, 5));
  swarmtrack::RagdollTracker ragdoll(rp);
  drive(ragdoll, r, frame);
  return 0;
}
