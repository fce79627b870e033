// Writes a generated OTB-style sequence (JPEG frames and 1-based ground truth) for the tests,
// or with --mot a MOTChallenge-style one (truth and detections).
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>

#include "synthetic_scene.h"

namespace {

void mkdirs(const std::string& dir) {  // mkdir -p
  for (size_t i = 0; i <= dir.size(); ++i)
    if (i == dir.size() || dir[i] == '/') mkdir(dir.substr(0, i).c_str(), 0755);
}

// Frame t of the scene as a JPEG at `dir` + `pattern` (numbered from 1); its object's box.
cv::Rect2d writeFrame(const swarmtrack::SyntheticScene& scene, int t, const std::string& dir,
                      const char* pattern) {
  cv::Mat f;
  scene.render(t, f);
  char name[32];
  snprintf(name, sizeof name, pattern, t + 1);
  cv::imwrite(dir + name, f, {cv::IMWRITE_JPEG_QUALITY, 95});
  return scene.box(t);
}

// A MOTChallenge-style sequence: the object's truth (id 1), a detection of it on every frame
// (score 50) and, from frame 20 on, a false one on the background every 10th frame (score 20).
int writeMot(const std::string& dir, int frames) {
  mkdirs(dir + "/img1");
  mkdirs(dir + "/gt");
  mkdirs(dir + "/det");
  FILE* info = fopen((dir + "/seqinfo.ini").c_str(), "w");
  fprintf(info, "[Sequence]\nname=GeneratedMot\nimDir=img1\nframeRate=25\nseqLength=%d\n"
          "imWidth=320\nimHeight=240\nimExt=.jpg\n", frames);
  fclose(info);
  swarmtrack::SyntheticScene scene({320, 240}, {48, 40}, 21);
  FILE* gt = fopen((dir + "/gt/gt.txt").c_str(), "w");
  FILE* det = fopen((dir + "/det/det.txt").c_str(), "w");
  for (int t = 0; t < frames; ++t) {
    const cv::Rect2d b = writeFrame(scene, t, dir, "/img1/%06d.jpg");
    fprintf(gt, "%d,1,%.2f,%.2f,%.2f,%.2f,1,-1,-1,-1\n", t + 1, b.x + 1, b.y + 1, b.width, b.height);
    fprintf(det, "%d,-1,%.2f,%.2f,%.2f,%.2f,50,-1,-1,-1\n", t + 1, b.x + 2, b.y, b.width, b.height);
    if (t >= 20 && t % 10 == 0) fprintf(det, "%d,-1,250,20,40,40,20,-1,-1,-1\n", t + 1);
  }
  fclose(gt);
  fclose(det);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--mot") return writeMot(argv[2], atoi(argv[3]));
  if (argc < 3) {
    fprintf(stderr, "usage: %s [--mot] DIR FRAMES\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const int frames = atoi(argv[2]);
  mkdirs(dir + "/img");
  swarmtrack::SyntheticScene scene({320, 240}, {48, 40}, 21);
  FILE* gt = fopen((dir + "/groundtruth_rect.txt").c_str(), "w");
  for (int t = 0; t < frames; ++t) {
    const cv::Rect2d b = writeFrame(scene, t, dir, "/img/%04d.jpg");
    fprintf(gt, "%.2f,%.2f,%.2f,%.2f\n", b.x + 1, b.y + 1, b.width, b.height);
  }
  fclose(gt);
  return 0;
}
