// Microbenchmarks of the core's hot paths (Google Benchmark).
#include <benchmark/benchmark.h>

#include <utility>

#include <opencv2/imgproc.hpp>

#include "swarmtrack/cell_features.h"
#include "swarmtrack/colour_contrast.h"
#include "swarmtrack/ncc_surface.h"
#include "swarmtrack/colour_response.h"
#include "swarmtrack/feature_maps.h"
#include "swarmtrack/patch_matcher.h"
#include "swarmtrack/ragdoll_tracker.h"
#include "swarmtrack/ssd_search.h"
#include "swarmtrack/swarm_tracker.h"
#include "synthetic_scene.h"

using namespace swarmtrack;

namespace {

std::vector<cv::Mat> frames(cv::Size size, cv::Size object, int n) {
  SyntheticScene scene(size, object, 3);
  std::vector<cv::Mat> out(n);
  for (int i = 0; i < n; ++i) scene.render(i, out[i]);
  return out;
}

void BM_SwarmUpdate(benchmark::State& state) {
  static const auto f = frames({640, 480}, {64, 64}, 60);
  SyntheticScene scene({640, 480}, {64, 64}, 3);
  SwarmParams p;
  p.particles = int(state.range(0));
  SwarmTracker t(p);
  t.init(f[0], scene.box(0));
  size_t i = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.update(f[i]));
    if (++i == f.size()) {  // start again rather than jump
      i = 1;
      t.init(f[0], scene.box(0));
    }
  }
}
BENCHMARK(BM_SwarmUpdate)->Arg(150)->Arg(1500)->Arg(5000);

void BM_Hunt(benchmark::State& state) {
  static const auto f = frames({320, 240}, {64, 64}, 2);
  SyntheticScene scene({320, 240}, {64, 64}, 3);
  SwarmParams p;
  if (state.range(0)) p.scent = kScentColour | kScentGradient;
  SwarmTracker t(p);
  t.init(f[0], scene.box(0));
  t.update(f[1]);
  for (auto _ : state)
    for (const auto& q : t.swarm()) benchmark::DoNotOptimize(t.huntAt(q, 1));
  state.SetItemsProcessed(state.iterations() * t.swarm().size());
  state.SetLabel(state.range(0) ? "colour and gradient scents, per swarm"
                                : "colour scents (the default), per swarm");
}
BENCHMARK(BM_Hunt)->Arg(0)->Arg(1);

void BM_SeparationSweep(benchmark::State& state) {
  std::vector<Vec2> pts, away;
  cv::RNG rng(1);
  for (int i = 0; i < state.range(0); ++i) pts.emplace_back(rng.gaussian(8), rng.gaussian(8));
  SeparationSweep sweep;
  for (auto _ : state) {
    sweep.compute(pts, 11, away);
    benchmark::DoNotOptimize(away.data());
  }
}
BENCHMARK(BM_SeparationSweep)->Arg(150)->Arg(1500)->Arg(5000);

// A window and a template of random BGR pixels (OpenCV's global generator: the same each run).
std::pair<cv::Mat, cv::Mat> randomWindowAndTemplate(cv::Size window, cv::Size templ) {
  cv::Mat w(window, CV_8UC3), t(templ, CV_8UC3);
  cv::randu(w, 0, 255);
  cv::randu(t, 0, 255);
  return {w, t};
}

void BM_SsdSurface(benchmark::State& state) {
  const auto [w, t] = randomWindowAndTemplate({33, 33}, {11, 11});
  cv::Mat r;
  SsdSearch search;
  for (auto _ : state) {
    if (state.range(0) == 2) {  // a particle's three views in one window: one preparation
      search.prepare(w, t.size());
      for (int k = 0; k < 3; ++k) search.surface(t, r);
    } else if (state.range(0)) {
      ssdSurface(w, t, r);
    } else {
      cv::matchTemplate(w, t, r, cv::TM_SQDIFF);
    }
    benchmark::DoNotOptimize(r.data);
  }
  state.SetLabel(state.range(0) == 2   ? "SsdSearch, a window and three templates"
                 : state.range(0) == 1 ? "ssdSurface, one window, one template"
                                       : "cv::matchTemplate TM_SQDIFF");
}
BENCHMARK(BM_SsdSurface)->Arg(2)->Arg(1)->Arg(0);

// The window's part of a particle's search alone: its pixel pairs and summed squares.
void BM_SsdPrepare(benchmark::State& state) {
  const auto [w, t] = randomWindowAndTemplate({33, 33}, {11, 11});
  SsdSearch search;
  for (auto _ : state) {
    search.prepare(w, t.size());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SsdPrepare);

// The first look's answer near a box (the look hold's step, every swarm frame): a 20 x 20
// BGR look, set once as the first look does, over the 30 x 30 shrunk area, against
// cv::matchTemplate.
void BM_NccSurface(benchmark::State& state) {
  const auto [image, templ] = randomWindowAndTemplate({30, 30}, {20, 20});
  cv::Mat r;
  NccSurface ncc;
  ncc.setTemplate(templ);
  for (auto _ : state) {
    if (state.range(0)) r = ncc.compute(image);
    else cv::matchTemplate(image, templ, r, cv::TM_CCOEFF_NORMED);
    benchmark::DoNotOptimize(r.data);
  }
  state.SetLabel(state.range(0) ? "NccSurface" : "cv::matchTemplate TM_CCOEFF_NORMED");
}
BENCHMARK(BM_NccSurface)->Arg(1)->Arg(0);

// The root's colour term per frame: object-likeness of every 11x11 place of its window.
void BM_PatchObjectness(benchmark::State& state) {
  cv::Mat frame(120, 120, CV_8UC3), w(33, 33, CV_8UC3), out, pixels, sums;
  cv::randu(frame, 0, 255);
  cv::randu(w, 0, 255);
  ColourContrast colours;
  colours.build(frame, cv::Rect(40, 40, 40, 40));
  for (auto _ : state) {
    colours.patchObjectness(w, {11, 11}, out, pixels, sums);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_PatchObjectness);

// A search window of a 20-pixel patch (60 frame pixels to 33: area averaging).
void BM_WindowResample(benchmark::State& state) {
  cv::Mat frame(480, 640, CV_8UC3), out;
  cv::randu(frame, 0, 255);
  const cv::Rect square(300, 200, 60, 60);
  SquareSampler sampler;
  for (auto _ : state) {
    if (state.range(0)) sampler.sample(frame, square, 33, out);
    else cv::resize(frame(square), out, {33, 33}, 0, 0, cv::INTER_AREA);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetLabel(state.range(0) ? "SquareSampler" : "cv::resize INTER_AREA");
}
BENCHMARK(BM_WindowResample)->Arg(1)->Arg(0);

// The root's window each look: 24 x 24 cells of 4 pixels, on a textured part of a scene.
void BM_CellFeatures(benchmark::State& state) {
  static const auto f = frames({640, 480}, {64, 64}, 1);
  const int side = int(state.range(0));  // 96: a root's window; 24: one of its scale samples
  const cv::Mat patch = f[0](cv::Rect(250, 170, side, side)).clone();
  CellFeatures features;
  std::vector<cv::Mat> maps;
  for (auto _ : state) {
    features.compute(patch, 4, true, maps);
    benchmark::DoNotOptimize(maps[0].data);
  }
}
BENCHMARK(BM_CellFeatures)->Arg(96)->Arg(24);

// The root's colour answer each look (Staple's histograms) on the same window, and one
// learning step.
void BM_ColourResponse(benchmark::State& state) {
  static const auto f = frames({640, 480}, {64, 64}, 1);
  const cv::Mat patch = f[0](cv::Rect(250, 170, 96, 96)).clone();
  ColourResponse colours;
  colours.learn(patch, cv::Rect2d(36, 36, 24, 24), 1.0);
  cv::Mat answer;
  for (auto _ : state) {
    if (state.range(0)) colours.learn(patch, cv::Rect2d(36, 36, 24, 24), 0.04);
    else colours.respond(patch, cv::Size2d(32, 32), 4, cv::Size(24, 24), answer);
    benchmark::DoNotOptimize(answer.data);
  }
}
BENCHMARK(BM_ColourResponse)->Arg(0)->Arg(1);

void BM_RagdollUpdate(benchmark::State& state) {
  static const auto f = frames({640, 480}, {160, 160}, 60);
  SyntheticScene scene({640, 480}, {160, 160}, 3);
  RagdollParams p;
  p.layout = Layout::DelaunayGrid;
  p.layout_params.particle_fraction = 0.1;
  p.layout_params.max_particles = int(state.range(0));
  RagdollTracker t(p);
  t.init(f[0], scene.box(0));
  size_t i = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.update(f[i]));
    if (++i == f.size()) {
      i = 1;
      t.init(f[0], scene.box(0));
    }
  }
}
BENCHMARK(BM_RagdollUpdate)->Arg(50)->Arg(200)->UseRealTime();

void BM_FeatureMapsAllFeatures(benchmark::State& state) {
  static const auto f = frames({640, 480}, {64, 64}, 1);
  FeatureMaps maps;
  FeatureSet set;
  set.gradient = set.laplacian = set.lbp = set.motion = set.salient = true;
  for (auto _ : state) maps.compute(f[0], cv::Rect(280, 200, 80, 80), set, Preprocess::None, 11, 3.0);
  state.SetLabel("80x80 region");
}
BENCHMARK(BM_FeatureMapsAllFeatures);

}  // namespace

BENCHMARK_MAIN();
