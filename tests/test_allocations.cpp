// Once tracking has started the cores allocate nothing per frame: checked by counting every
// malloc-family call made from this process while frames are tracked. OpenCV's loops run on
// the calling thread here: a worker thread takes its per-thread state (3 allocations) the
// first time it runs a loop body, and on a loaded machine a worker may first join a loop long
// after the warm-up (seen once in CI). Every loop body still runs, and is counted, here.
#include <string>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include <opencv2/core/utility.hpp>

#include "frame_convert.h"
#include "overlay.h"
#include "swarmtrack/ragdoll_tracker.h"
#include "swarmtrack/first_look.h"
#include "swarmtrack/look_hold.h"
#include "swarmtrack/swarm_tracker.h"
#include "synthetic_scene.h"
#include "track_drawing.h"
#include "track_set.h"

// AddressSanitizer owns malloc: under it this test has nothing to count and is skipped.
#if defined(__SANITIZE_ADDRESS__)
#define SWARMTRACK_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SWARMTRACK_UNDER_ASAN 1
#endif
#endif

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void note() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
}
}  // namespace

#ifndef SWARMTRACK_UNDER_ASAN
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
}


// Interposed for the whole test binary (and the libraries it loads).
extern "C" void* malloc(size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  note();
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  note();
  return __libc_realloc(p, n);
}
extern "C" int posix_memalign(void** p, size_t align, size_t n) {
  note();
  *p = __libc_memalign(align, n);
  return *p ? 0 : ENOMEM;
}
extern "C" void* aligned_alloc(size_t align, size_t n) {
  note();
  return __libc_memalign(align, n);
}
extern "C" void* memalign(size_t align, size_t n) {
  note();
  return __libc_memalign(align, n);
}
#endif

using namespace swarmtrack;

namespace {

// Before any test runs (a global environment).
class OneThread : public ::testing::Environment {
 public:
  void SetUp() override { cv::setNumThreads(1); }
};
const auto* const kOneThread = ::testing::AddGlobalTestEnvironment(new OneThread);

#ifdef SWARMTRACK_UNDER_ASAN
#define SKIP_UNDER_ASAN() GTEST_SKIP() << "AddressSanitizer replaces malloc"
#else
#define SKIP_UNDER_ASAN() (void)0
#endif

template <class T>
long allocationsWhileTracking(T& tracker, const SyntheticScene& scene, int warm, int frames) {
  std::vector<cv::Mat> f(size_t(warm + frames));
  for (size_t i = 0; i < f.size(); ++i) scene.render(int(i), f[i]);
  tracker.init(f[0], scene.box(0));
  for (int i = 1; i < warm; ++i) tracker.update(f[size_t(i)]);
  allocations = 0;
  counting = true;
  for (int i = warm; i < warm + frames; ++i) tracker.update(f[size_t(i)]);
  counting = false;
  return allocations.load();
}

}  // namespace

TEST(Allocations, CountingWorks) {
  SKIP_UNDER_ASAN();
  counting = true;
  void* p = std::malloc(10);
  counting = false;
  std::free(p);
  EXPECT_EQ(allocations.load(), 1);
}

// A named variation of the default parameters, and how many allocations a frame it may make
// (0 but where an OpenCV function it calls allocates its own kernels or lists on every call).
template <class P>
struct Variant {
  const char* name;
  void (*apply)(P&);
  int per_frame = 0;
};

// The variants change the thesis' swarm (150 particles, n = 11: the bounds on OpenCV's own
// allocations grow with the region its filters see); "defaults" is the element's.
const Variant<SwarmParams> kSwarmVariants[] = {
    {"defaults", [](SwarmParams&) {}},
    {"the thesis' swarm", [](SwarmParams&) {}},
    {"scent=lbp", [](SwarmParams& p) { p.scent = kScentLbp; }},
    // cv::Sobel builds its filter engine on every call: 34 allocations.
    {"scent=gradient", [](SwarmParams& p) { p.scent = kScentGradient; }, 40},
    // cv::Sobel and cv::Laplacian: 48.
    {"scent=laplacian", [](SwarmParams& p) { p.scent = kScentLaplacian; }, 50},
    {"every scent, 3 prey remembered",
     [](SwarmParams& p) {
       p.scent = kScentColour | kScentLbp | kScentGradient | kScentLaplacian;
       p.scent_list_size = 3;
     },
     50},
    {"intensity=gradient", [](SwarmParams& p) { p.intensity = kIntensityGradient; }, 40},
    {"intensity=inverted-gradient",
     [](SwarmParams& p) { p.intensity = kIntensityInvertedGradient; }, 40},
    {"intensity=motion", [](SwarmParams& p) { p.intensity = kIntensityMotion; }},
    // cv::goodFeaturesToTrack: its eigenvalue maps and corner lists, about 130 (more corners
    // where the region read is larger: it holds the box since the look holds the swarm).
    {"intensity=salient", [](SwarmParams& p) { p.intensity = kIntensitySalient; }, 140},
    {"intensity=pheromone", [](SwarmParams& p) { p.intensity = kIntensityPheromone; }},
    {"every intensity, averaged",
     [](SwarmParams& p) {
       p.intensity = kIntensityGradient | kIntensityInvertedGradient | kIntensityMotion |
                     kIntensitySalient | kIntensityPheromone;
       p.combination = IntensityCombination::Average;
     },
     170},
    {"static weights", [](SwarmParams& p) { p.weighting = Weighting::Static; }},
    // cv::GaussianBlur's and cv::bilateralFilter's kernels: 23 and 71.
    {"preprocess=gaussian", [](SwarmParams& p) { p.preprocess = Preprocess::Gaussian; }, 25},
    {"preprocess=median", [](SwarmParams& p) { p.preprocess = Preprocess::Median; }},
    {"preprocess=bilateral", [](SwarmParams& p) { p.preprocess = Preprocess::Bilateral; }, 75},
    {"weighted windows, tiredness, exploration, pyramid",
     [](SwarmParams& p) {
       p.weighted_windows = true;
       p.tiredness = true;
       p.exploration = 0.5;
       p.pyramid_levels = 2;
     }},
    {"min-objectness=0", [](SwarmParams& p) { p.min_objectness = 0.0; }},
};

// Every scent, intensity, weighting, preprocessing and behaviour of chapter 4, alone or
// together: nothing allocated per frame but by the OpenCV filters named above, and those
// within their bound.
TEST(Allocations, SwarmTrackerAllocatesNothingPerFrame) {
  SKIP_UNDER_ASAN();
  SyntheticScene scene({320, 240}, {40, 40}, 2);
  for (const auto& v : kSwarmVariants) {
    SwarmParams p;
    if (v.name != std::string("defaults")) p.particles = 150, p.window = 11;
    v.apply(p);
    SwarmTracker t(p);
    const long n = allocationsWhileTracking(t, scene, 20, 100);
    if (v.per_frame == 0)
      EXPECT_EQ(n, 0) << v.name;
    else
      EXPECT_LE(n, 100 * v.per_frame) << v.name;
  }
}

const Variant<RagdollParams> kRagdollVariants[] = {
    {"defaults (salient layout, canonic updates)", [](RagdollParams&) {}},
    {"layout=simple-grid", [](RagdollParams& p) { p.layout = Layout::SimpleGrid; }},
    {"layout=rigid-grid", [](RagdollParams& p) { p.layout = Layout::RigidGrid; }},
    {"layout=delaunay-grid", [](RagdollParams& p) { p.layout = Layout::DelaunayGrid; }},
    {"layout=klt", [](RagdollParams& p) { p.layout = Layout::Klt; }},
    {"update=none", [](RagdollParams& p) { p.update = UpdatePolicy::None; }},
    {"update=full", [](RagdollParams& p) { p.update = UpdatePolicy::Full; }},
    {"mass=matching", [](RagdollParams& p) { p.mass = MassPolicy::Matching; }},
    {"mass=utility", [](RagdollParams& p) { p.mass = MassPolicy::Utility; }},
    {"mass=matching-utility", [](RagdollParams& p) { p.mass = MassPolicy::MatchingUtility; }},
    {"mass=link-stress", [](RagdollParams& p) { p.mass = MassPolicy::LinkStress; }},
    {"mass=uniform", [](RagdollParams& p) { p.mass = MassPolicy::Uniform; }},
    {"no root, no partner swarm, no scale",
     [](RagdollParams& p) {
       p.root = false;
       p.partner_swarm = false;
       p.adapt_scale = false;
     }},
    {"no colour weight, no distractors",
     [](RagdollParams& p) {
       p.colour_weight = 0.0;
       p.distractors = 0;
     }},
};

// The ragdoll resamples its windows with SquareSampler (cv::resize allocates coefficient
// tables at every non-integer scale), transforms its correlation root's features with
// cv::hal::DFT2D plans made at the start (cv::dft allocates on every call), and its view banks
// take their memory at the start: with the correlation root nothing is allocated per frame,
// while the banks fill or after, in every layout, update and mass policy. The SSD root's
// distractors still take theirs as they come (below).
TEST(Allocations, RagdollTrackerAllocatesNothingPerFrame) {
  SKIP_UNDER_ASAN();
  SyntheticScene scene({320, 240}, {60, 60}, 2);
  for (const auto& v : kRagdollVariants) {
    RagdollParams p;
    v.apply(p);
    RagdollTracker t(p);
    EXPECT_EQ(allocationsWhileTracking(t, scene, 20, 100), 0) << v.name;
  }
}

TEST(Allocations, SsdRootAllocatesOnlyWhileItsDistractorsFill) {
  SKIP_UNDER_ASAN();
  SyntheticScene scene({320, 240}, {60, 60}, 2);
  RagdollParams p;
  p.visual = VisualProcess::Ssd;
  p.layout = Layout::DelaunayGrid;
  RagdollTracker t(p);
  // Each distractor slot takes a patch (its pixels and their header) and the list grows:
  // 11 allocations for 4 slots here.
  EXPECT_LE(allocationsWhileTracking(t, scene, 20, 100), 2 * 2 * p.distractors);
  EXPECT_EQ(allocationsWhileTracking(t, scene, 300, 100), 0) << "once they are full";
}

// The target's first look, checked at the tracker's box (the verdict, while tracking) and
// searched for tile by tile (re-acquisition, while lost): nothing allocated once warm.
TEST(Allocations, FirstLookChecksAndSearchesWithoutAllocating) {
  SKIP_UNDER_ASAN();
  SyntheticScene scene({320, 240}, {40, 40}, 2);
  std::vector<cv::Mat> f(60);
  for (size_t i = 0; i < f.size(); ++i) scene.render(int(i), f[i]);
  FirstLook look;
  look.learn(f[0], scene.box(0));
  auto run = [&](int from, int to, bool lost) {
    for (int i = from; i < to; ++i) {
      look.plan(f[size_t(i)].size(), {0, 0, 80, 80}, scene.box(i).size());
      look.evidence(f[size_t(i)], scene.box(i));
      look.remember(f[size_t(i)], scene.box(i));  // the recent look, and its check after a flush
      look.recalls(f[size_t(i)], scene.box(i));
      look.step(f[size_t(i)], lost);
    }
  };
  run(1, 30, true);  // two sweeps of the 320x240 frame: every tile and zoom seen once
  allocations = 0;
  counting = true;
  run(30, 60, true);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
}

// The swarm held on its first look (issue 20), on an object that grows and shrinks: the
// hold's answers at every size it tries allocate nothing once warm.
TEST(Allocations, LookHoldAllocatesNothingPerFrame) {
  SKIP_UNDER_ASAN();
  SyntheticScene scene({320, 240}, {40, 40}, 2);
  scene.setZoom(std::log(1.4), 240);  // 40 -> 56 (frame 60) -> 30 px (frame 160)
  std::vector<cv::Mat> f(160);
  for (size_t i = 0; i < f.size(); ++i) scene.render(int(i), f[i]);
  SwarmTracker tracker;
  FirstLook look;
  LookHold hold;
  tracker.init(f[0], scene.box(0));
  look.learn(f[0], scene.box(0));
  hold.start(scene.box(0));
  auto run = [&](int from, int to) {
    for (int i = from; i < to; ++i) {
      Estimate e = tracker.update(f[size_t(i)]);
      hold.step(look, f[size_t(i)], tracker, e);
    }
  };
  run(1, 40);
  allocations = 0;
  counting = true;
  run(40, 160);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_LT(hold.size().width, 36.0) << "it followed the object down";
}

// A detection round once the tracks are up (no births, no endings): the association's cost
// matrix, its assignment and the likeness asked of each pair reuse their memory, even as the
// number of detections changes from round to round.
TEST(Allocations, DetectionRoundsAllocateNothingOnceTheTracksAreUp) {
  SKIP_UNDER_ASAN();
  TrackSet set;
  unsigned next = 1;
  const std::function<unsigned()> new_id = [&] { return next++; };
  const TrackSet::Likeness likeness = [](Track&, const cv::Rect2d&) { return 0.8; };
  std::vector<Detection> all;
  for (int k = 0; k < 12; ++k) all.push_back({k, cv::Rect2d(40.0 * k, 50, 30, 60)});
  std::vector<Detection> round;
  round.reserve(all.size());
  auto detect = [&](size_t missing) {  // every detection but one, in turn
    round.clear();
    for (size_t k = 0; k < all.size(); ++k)
      if (k != missing) round.push_back(all[k]);
    set.associate(round, Correction::Never, 64, DetectionRules(), new_id, likeness);
  };
  for (int r = 0; r < 4; ++r) set.associate(all, Correction::Never, 64, DetectionRules(), new_id);
  ASSERT_EQ(set.tracks().size(), all.size());
  detect(all.size());
  allocations = 0;
  counting = true;
  for (size_t r = 0; r < 40; ++r) detect(r % 2 ? all.size() : r % all.size());
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(set.tracks().size(), all.size()) << "no track ended on one missed round";
}

// The elements' drawing: shapes in flat arrays, trails in a ring, segments drawn one by one.
// Once warm nothing is allocated, except by cv::putText for the ids (once per plane drawn).
TEST(Allocations, DrawingAllocatesNothingOnceWarm) {
  SKIP_UNDER_ASAN();
  gst_init(nullptr, nullptr);
  Track t;
  t.id = 12;
  t.estimate.box = cv::Rect2d(50, 50, 40, 40);
  t.estimate.centre = cv::Point2d(70, 70);
  for (int i = 0; i < 100; ++i) t.trail.push(cv::Point2f(float(i), float(i)));
  t.particles.assign(200, ParticleSample{60, 60, 0.5f, 1.f});
  for (unsigned i = 0; i + 1 < 200; i += 2) t.links.push_back({i, i + 1, 5.f, 0.1f});
  const unsigned everything_but_ids =
      kDrawBox | kDrawCentroid | kDrawParticles | kDrawTrails | kDrawLinks | kDrawMasses;
  for (GstVideoFormat format : {GST_VIDEO_FORMAT_BGRx, GST_VIDEO_FORMAT_I420}) {
    GstVideoInfo info;
    gst_video_info_set_format(&info, format, 320, 240);
    GstBuffer* buf = gst_buffer_new_allocate(nullptr, info.size, nullptr);
    Overlay overlay;
    auto drawn = [&](unsigned draw) {
      GstVideoFrame frame;
      EXPECT_TRUE(gst_video_frame_map(&frame, &info, buf, GST_MAP_READWRITE));
      overlay.clear();
      counting = true;
      const long before = allocations.load();
      drawTrack(overlay, t, draw, cv::Size(320, 240));
      overlay.render(&frame);
      const long n = allocations.load() - before;
      counting = false;
      gst_video_frame_unmap(&frame);
      return n;
    };
    drawn(everything_but_ids | kDrawIds);  // warm
    const int planes = int(GST_VIDEO_INFO_N_PLANES(&info));
    for (int frame = 0; frame < 5; ++frame) {
      EXPECT_EQ(drawn(everything_but_ids), 0) << gst_video_format_to_string(format);
      EXPECT_LE(drawn(everything_but_ids | kDrawIds), planes) << "putText, once per plane";
    }
    gst_buffer_unref(buf);
  }
}

// Reading a region of a frame into the trackers' BGR picture: once the scratch buffers have
// grown to the largest region, nothing, in any layout, as regions change size from frame to
// frame (cvtColor's swizzles for packed RGB included); nor into the scaled picture of a target
// above the working size (BilinearSampler, where cv::resize allocated its tables on every call).
TEST(Allocations, FrameConversionAllocatesNothingOnceWarm) {
  SKIP_UNDER_ASAN();
  gst_init(nullptr, nullptr);
  for (GstVideoFormat format :
       {GST_VIDEO_FORMAT_RGB, GST_VIDEO_FORMAT_BGR, GST_VIDEO_FORMAT_RGBx, GST_VIDEO_FORMAT_BGRA,
        GST_VIDEO_FORMAT_xRGB, GST_VIDEO_FORMAT_ABGR, GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_NV12,
        GST_VIDEO_FORMAT_YUY2, GST_VIDEO_FORMAT_UYVY, GST_VIDEO_FORMAT_GRAY8}) {
    GstVideoInfo info;  // odd sizes: regions that end on an odd edge take another path
    gst_video_info_set_format(&info, format, 321, 241);
    GstBuffer* buf = gst_buffer_new_allocate(nullptr, info.size, nullptr);
    gst_buffer_memset(buf, 0, 0x80, info.size);
    GstVideoFrame frame;
    ASSERT_TRUE(gst_video_frame_map(&frame, &info, buf, GST_MAP_READ));
    cv::Mat bgr(241, 321, CV_8UC3), scaled(89, 118, CV_8UC3);
    ConvertScratch scratch;
    // A box moving to the edge, a search tile: three sizes, one of them on the odd corner.
    auto convert = [&] {
      frameRegionToBgr(&frame, cv::Rect(31, 17, 150, 101), bgr, scratch);
      frameRegionToBgr(&frame, cv::Rect(200, 150, 121, 91), bgr, scratch);
      frameRegionToBgr(&frame, cv::Rect(3, 5, 40, 30), bgr, scratch);
      frameRegionToScaledBgr(&frame, cv::Rect(10, 7, 61, 40), 0.37, scaled, scratch);
      frameRegionToScaledBgr(&frame, cv::Rect(70, 51, 48, 38), 0.37, scaled, scratch);
      frameRegionToScaledBgr(&frame, cv::Rect(1, 1, 15, 12), 0.37, scaled, scratch);
    };
    convert();  // warm
    counting = true;
    const long before = allocations.load();
    for (int i = 0; i < 5; ++i) convert();
    const long n = allocations.load() - before;
    counting = false;
    EXPECT_EQ(n, 0) << gst_video_format_to_string(format);
    gst_video_frame_unmap(&frame);
    gst_buffer_unref(buf);
  }
}
