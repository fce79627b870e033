// Speed-up of ragdolltrack's parallel matching: the same track (a generated 640x480 scene, a
// ragdoll of about `--particles` particles) timed with 1 thread and with every core.
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "swarmtrack/ragdoll_tracker.h"
#include "synthetic_scene.h"

using namespace swarmtrack;

static double run(const std::vector<cv::Mat>& frames, const cv::Rect2d& box, int particles,
                  size_t* count) {
  RagdollParams p;
  p.layout = Layout::DelaunayGrid;  // a grid reaches any particle count
  p.layout_params.max_particles = particles;
  p.layout_params.particle_fraction = 0.1;  // a denser grid, to reach the count
  RagdollTracker t(p);
  t.init(frames[0], box);
  *count = t.body().particles.size();
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 1; i < frames.size(); ++i) t.update(frames[i]);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
             .count() / double(frames.size() - 1);
}

int main(int argc, char** argv) {
  int particles = 200, repeat = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--particles")) particles = atoi(argv[i + 1]);
    if (!strcmp(argv[i], "--repeat")) repeat = atoi(argv[i + 1]);
  }
  SyntheticScene scene({640, 480}, {160, 160}, 9);
  std::vector<cv::Mat> frames(120);
  for (size_t i = 0; i < frames.size(); ++i) scene.render(int(i), frames[i]);
  const int cores = cv::getNumberOfCPUs();
  std::vector<double> one, all;
  size_t count = 0;
  for (int r = 0; r < repeat; ++r) {  // interleaved, so load changes hit both alike
    cv::setNumThreads(1);
    one.push_back(run(frames, scene.box(0), particles, &count));
    cv::setNumThreads(cores);
    all.push_back(run(frames, scene.box(0), particles, &count));
  }
  std::sort(one.begin(), one.end());
  std::sort(all.begin(), all.end());
  const double m1 = one[one.size() / 2], mn = all[all.size() / 2];
  printf("ragdoll of %zu particles, 640x480, median of %d runs: 1 thread %.2f ms/frame, "
         "%d threads %.2f ms/frame, speed-up %.2fx\n", count, repeat, m1, cores, mn, m1 / mn);
  return 0;
}
