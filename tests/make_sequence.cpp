// Writes a generated OTB-style sequence (JPEG frames and 1-based ground truth) for the tests.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>

#include "synthetic_scene.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s DIR FRAMES\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const int frames = atoi(argv[2]);
  std::string path;
  for (size_t i = 0; i <= dir.size(); ++i)  // mkdir -p DIR/img
    if (i == dir.size() || dir[i] == '/') mkdir(dir.substr(0, i).c_str(), 0755);
  mkdir((dir + "/img").c_str(), 0755);
  swarmtrack::SyntheticScene scene({320, 240}, {48, 40}, 21);
  FILE* gt = fopen((dir + "/groundtruth_rect.txt").c_str(), "w");
  cv::Mat f;
  for (int t = 0; t < frames; ++t) {
    scene.render(t, f);
    char name[32];
    snprintf(name, sizeof name, "/img/%04d.jpg", t + 1);
    cv::imwrite(dir + name, f, {cv::IMWRITE_JPEG_QUALITY, 95});
    const cv::Rect2d b = scene.box(t);
    fprintf(gt, "%.2f,%.2f,%.2f,%.2f\n", b.x + 1, b.y + 1, b.width, b.height);
  }
  fclose(gt);
  return 0;
}
