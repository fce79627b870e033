// The target's first look (issue 17): evidence of being on the target that the background
// cannot fake, and re-acquisition: a lost track searches the whole frame for the look and goes
// on from where it finds it, with the same id; it never settles on background.
#include <opencv2/imgproc.hpp>

#include "element_fixture.h"
#include "swarmtrack/first_look.h"
#include "swarmtrack/ncc_surface.h"
#include "swarmtrack/track_verdict.h"

using namespace swarmtrack;
using namespace swarmtrack::test;

namespace {

constexpr int kSeeds = 10;

// Sweeps `frame` with a lost search until it finds something or `frames` pass; the frames
// read only the tiles planned for them (the rest of the picture is black).
std::optional<cv::Rect2d> sweep(FirstLook& r, const cv::Mat& frame, int frames,
                                int* taken, const cv::Rect& tracked = {0, 0, 60, 60}) {
  r.step(frame, true);  // lost: the sweep starts on the next frame
  cv::Mat seen(frame.size(), frame.type());
  for (*taken = 1; *taken <= frames; ++*taken) {
    const cv::Rect tile = r.plan(frame.size(), tracked, {40, 40});
    EXPECT_FALSE(tile.empty());
    EXPECT_LE(tile.area(), std::max(tracked.area(), 256 * 256))
        << "no more pixels than tracking reads, or a 256 x 256 tile";
    EXPECT_GE(tile.width, 2 * 40 * 0.8);
    EXPECT_GE(tile.height, 2 * 40 * 0.8) << "twice the target each way, at the smallest zoom";
    seen.setTo(cv::Scalar::all(0));
    frame(tile).copyTo(seen(tile));
    if (auto found = r.step(seen, true)) return found;
  }
  return std::nullopt;
}

// The first look of the scene's object, learnt on its frame 0.
FirstLook firstLookOf(const SyntheticScene& scene) {
  cv::Mat frame;
  scene.render(0, frame);
  FirstLook look;
  look.learn(frame, scene.box(0));
  return look;
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  return (a & b).area() / (a | b).area();
}

}  // namespace

TEST(Reacquisition, FindsTheTargetWhereverItReturns) {
  int found = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    SyntheticScene scene({320, 240}, {40, 40}, seed);
    FirstLook r = firstLookOf(scene);
    cv::Mat later;
    ASSERT_TRUE(r.ready());
    EXPECT_GE(r.fineLevel(), 0.6);
    const int t = 60 + int(seed) * 7;  // far along its path
    scene.render(t, later);
    int taken = 0;
    const auto box = sweep(r, later, 40, &taken);
    if (box && iou(*box, scene.box(t)) >= 0.5) ++found;
    if (box) {
      EXPECT_GE(iou(*box, scene.box(t)), 0.5) << "seed " << seed << ": not elsewhere";
    }
    EXPECT_LE(taken, 30) << "seed " << seed << ": within one sweep of the 320x240 frame";
  }
  EXPECT_GE(found, kSeeds * 9 / 10);
}

TEST(Reacquisition, NeverSettlesOnBackground) {
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    SyntheticScene scene({320, 240}, {40, 40}, seed);
    scene.hide(1, 1000);
    FirstLook r = firstLookOf(scene);
    cv::Mat frame;
    for (int t = 1; t < 60; t += 20) {
      scene.render(t, frame);
      int taken = 0;
      EXPECT_FALSE(sweep(r, frame, 30, &taken)) << "seed " << seed << ", frame " << t;
    }
  }
}

// The direct normalised cross-correlation against OpenCV's (the oracle), in colour and gray,
// at the look's sizes and at odd ones, with a flat patch in the image. Each template is set
// once and kept for every image after it, as the first look does.
TEST(NccSurface, SameAsOpenCv) {
  cv::RNG rng(7);
  NccSurface ncc;
  for (int type : {CV_8UC3, CV_8UC1})
    for (cv::Size templ_size : {cv::Size(8, 8), cv::Size(20, 20), cv::Size(5, 11)}) {
      cv::Mat templ(templ_size, type);
      rng.fill(templ, cv::RNG::UNIFORM, 0, 256);
      ncc.setTemplate(templ);
      for (cv::Size image_size : {cv::Size(32, 32), cv::Size(30, 30), cv::Size(47, 23)}) {
        if (templ_size.width > image_size.width || templ_size.height > image_size.height) continue;
        cv::Mat image(image_size, type), want;
        rng.fill(image, cv::RNG::UNIFORM, 0, 256);
        image(cv::Rect(0, 0, image.cols / 2, image.rows / 2)).setTo(cv::Scalar::all(90));
        cv::matchTemplate(image, templ, want, cv::TM_CCOEFF_NORMED);
        const cv::Mat got = ncc.compute(image);
        ASSERT_EQ(got.size(), want.size());
        for (int y = 0; y < got.rows; ++y)
          for (int x = 0; x < got.cols; ++x) {
            const float w = want.at<float>(y, x);
            if (!std::isfinite(w) || std::abs(w) > 1.0f) continue;  // OpenCV's flat places
            ASSERT_NEAR(got.at<float>(y, x), w, 2e-3)
                << x << "," << y << " of " << image_size << " / " << templ_size;
          }
      }
    }
}

// Against the sums written out (each channel centred on its own mean, as matchTemplate's
// TM_CCOEFF_NORMED), for 1 to 4 channels and every template width up to 24: every row length
// meets each step and tail of the cross term's vector loops. The meson test
// ncc_without_avx2 runs this again with OPENCV_CPU_DISABLE=AVX2, on the 128-bit path.
TEST(NccSurface, ExactForEveryChannelCountAndWidth) {
  cv::RNG rng(11);
  NccSurface ncc;
  for (int cn = 1; cn <= 4; ++cn)
    for (int w = 1; w <= 24; ++w) {
      cv::Mat templ(3, w, CV_8UC(cn)), image(5, w + 4, CV_8UC(cn));
      rng.fill(templ, cv::RNG::UNIFORM, 0, 256);
      rng.fill(image, cv::RNG::UNIFORM, 0, 256);
      const cv::Mat got = ncc.compute(image, templ);
      ASSERT_EQ(got.size(), cv::Size(5, 3));
      const int n = templ.rows * templ.cols;
      double tmean[4] = {0, 0, 0, 0}, tnorm = 0.0;
      for (int j = 0; j < templ.rows; ++j)
        for (int k = 0; k < w * cn; ++k) tmean[k % cn] += templ.ptr<uint8_t>(j)[k] / double(n);
      for (int j = 0; j < templ.rows; ++j)
        for (int k = 0; k < w * cn; ++k)
          tnorm += std::pow(templ.ptr<uint8_t>(j)[k] - tmean[k % cn], 2);
      for (int y = 0; y < got.rows; ++y)
        for (int x = 0; x < got.cols; ++x) {
          double imean[4] = {0, 0, 0, 0}, num = 0.0, var = 0.0;
          for (int j = 0; j < templ.rows; ++j)
            for (int k = 0; k < w * cn; ++k)
              imean[k % cn] += image.ptr<uint8_t>(y + j)[x * cn + k] / double(n);
          for (int j = 0; j < templ.rows; ++j)
            for (int k = 0; k < w * cn; ++k) {
              const double i = image.ptr<uint8_t>(y + j)[x * cn + k] - imean[k % cn];
              num += i * (templ.ptr<uint8_t>(j)[k] - tmean[k % cn]);
              var += i * i;
            }
          ASSERT_NEAR(got.at<float>(y, x), num / std::sqrt(var * tnorm), 1e-5)
              << cn << " channels, width " << w << ", place " << x << "," << y;
        }
    }
}

// The first look searches a shrunk whole frame when it learns, for each target: the scratch
// must stay a 16-bit copy of the image and the float answers (about 12 bytes a value with the
// kept buffers' room to grow); integral images of doubles added 128 more.
TEST(NccSurface, ScratchFollowsTheImage) {
  NccSurface ncc;
  cv::Mat templ(8, 8, CV_8UC3), image(270, 480, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(templ, cv::RNG::UNIFORM, 0, 256);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  ncc.compute(image, templ);
  const size_t values = image.total() * image.channels();
  EXPECT_LT(ncc.bytes(), values * 16);
}

// The look's evidence: full on the target wherever it goes, none on the background beside it.
TEST(FirstLook, EvidenceOnTheTargetNotBesideIt) {
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    SyntheticScene scene({320, 240}, {40, 40}, seed);
    FirstLook look = firstLookOf(scene);
    cv::Mat frame;
    for (int t = 10; t < 200; t += 47) {
      scene.render(t, frame);
      const cv::Rect2d on = scene.box(t);
      EXPECT_GE(look.evidence(frame, on), 0.8) << "seed " << seed << ", frame " << t;
      const cv::Rect2d beside = on + cv::Point2d(on.x > 160 ? -60 : 60, 0);
      EXPECT_LE(look.evidence(frame, beside), 0.2) << "seed " << seed << ", frame " << t;
    }
  }
}

// The verdict: the tracker's own confidence, blended with the look's evidence as the tracker
// weighs it, decides lost; with no weight, lost is the tracker's own rule.
TEST(TrackVerdict, ALookThatFailsLosesADoubtfulTrack) {
  SyntheticScene scene({320, 240}, {40, 40}, 3);
  FirstLook look = firstLookOf(scene);
  cv::Mat frame;
  scene.render(0, frame);
  const cv::Rect2d beside = scene.box(0) + cv::Point2d(scene.box(0).x > 160 ? -60 : 60, 0);
  for (double weight : {0.0, 0.35}) {
    TrackVerdict verdict;
    verdict.setThresholds(0.25, 0.4);
    int lost_at = -1;
    for (int t = 0; t < 10; ++t) {
      Estimate e;
      e.box = beside;
      e.confidence = 0.35;  // a tracker fooled by the background: doubtful, not lost
      verdict.judge(look, frame, weight, e);
      if (e.lost && lost_at < 0) lost_at = t;
      if (weight == 0.0) {
        EXPECT_DOUBLE_EQ(e.confidence, 0.35);
      }
    }
    if (weight == 0.0) {
      EXPECT_EQ(lost_at, -1) << "its own rule: 0.35 is above 0.25";
    } else {
      EXPECT_EQ(lost_at, 2) << "three frames below the threshold";
    }
  }
}

// Each sweep (one zoom, its own tile size) starts at the top left and covers the whole frame,
// whatever zoom the sweep before it had and wherever it ended.
TEST(Reacquisition, EverySweepCoversTheWholeFrame) {
  SyntheticScene scene({320, 240}, {40, 40}, 1);
  FirstLook r = firstLookOf(scene);
  const cv::Mat black(240, 320, CV_8UC3, cv::Scalar::all(0));
  r.step(black, true);  // lost: the sweep starts on the next frame
  cv::Mat covered(black.size(), CV_8U, cv::Scalar(0));
  cv::Size tile_size;
  int sweeps = 0;
  for (int frame = 0; frame < 200 && sweeps < 6; ++frame) {
    const cv::Rect tile = r.plan(black.size(), {0, 0, 60, 60}, {40, 40});
    ASSERT_FALSE(tile.empty());
    if (tile.size() != tile_size) {  // a new sweep, at the next zoom
      if (frame > 0) {
        EXPECT_EQ(cv::countNonZero(covered), covered.total()) << "sweep " << sweeps;
        ++sweeps;
      }
      EXPECT_EQ(tile.tl(), cv::Point(0, 0)) << "sweep " << sweeps << " starts at the top";
      covered.setTo(0);
      tile_size = tile.size();
    }
    covered(tile).setTo(255);
    EXPECT_FALSE(r.step(black, true)) << "nothing to find in a black frame";
  }
  EXPECT_EQ(sweeps, 6);
}

TEST(Reacquisition, AFlatFirstLookIsNotSearched) {
  const cv::Mat grey(240, 320, CV_8UC3, cv::Scalar::all(90));
  FirstLook r;
  r.learn(grey, cv::Rect2d(100, 100, 40, 40));
  EXPECT_FALSE(r.ready());
  EXPECT_TRUE(r.plan(grey.size(), {0, 0, 60, 60}, {40, 40}).empty());
  EXPECT_FALSE(r.step(grey, true));
}

namespace {

class Reacquiring : public ElementTest, public ::testing::WithParamInterface<const char*> {
 protected:
  std::string factory() const override { return GetParam(); }
  struct Run {
    int found_at = -1;     // first frame on the object, and not lost, after its return
    int found_messages = 0;
    int lost_messages = 0;
    unsigned ids = 0;      // ids seen other than the first
  };
  // Tracks the scene of `seed` from frame 0, with the object away over [kAway, back).
  Run run(unsigned seed, int back, int frames) {
    scene_ = SyntheticScene({320, 240}, {40, 40}, seed);
    scene_.hide(kAway, back);
    g_signal_emit_by_name(h_->element, "reset");
    set("roi", roiOf(0).c_str());
    Run r;
    int first_id = 0;
    for (int t = 0; t < frames; ++t) {
      GstBuffer* out = push(t);
      GstVideoRegionOfInterestMeta* m = roiMeta(out);
      EXPECT_NE(m, nullptr);
      if (m) {
        if (t == 0) first_id = m->id;
        r.ids += m->id != first_id;
        const cv::Rect2d box(m->x, m->y, m->w, m->h);
        if (t >= back && r.found_at < 0 && !roiParam(m, "lost") &&
            iou(box, scene_.box(t)) >= 0.3)
          r.found_at = t;
      }
      gst_buffer_unref(out);
      while (GstMessage* msg = gst_bus_pop_filtered(bus_, GST_MESSAGE_ELEMENT)) {
        const GstStructure* s = gst_message_get_structure(msg);
        r.found_messages += gst_structure_has_name(s, message("-found").c_str());
        r.lost_messages += gst_structure_has_name(s, message("-lost").c_str());
        gst_message_unref(msg);
      }
    }
    return r;
  }
  static constexpr int kAway = 20, kBack = 70;
};

}  // namespace

// Away for 50 frames, the object comes back more than 100 pixels from where it left.
TEST_P(Reacquiring, FoundWithinThirtyFramesOfItsReturn) {
  int found = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const Run r = run(seed, kBack, kBack + 40);
    EXPECT_EQ(r.ids, 0u) << "seed " << seed << ": the same track goes on";
    EXPECT_GE(r.lost_messages, 1) << "seed " << seed << ": lost while it was away";
    const bool in_time = r.found_at >= 0 && r.found_at < kBack + 30;
    found += in_time;
    if (in_time) {
      EXPECT_GE(r.found_messages, 1) << "seed " << seed;
    }
  }
  EXPECT_GE(found, kSeeds * 9 / 10) << "found again in at least 90% of the runs";
}

TEST_P(Reacquiring, NoTrackOnTheBackgroundWhenItNeverReturns) {
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const Run r = run(seed, 100000, 150);
    EXPECT_EQ(r.found_messages, 0) << "seed " << seed << ": found on background";
  }
}

TEST_P(Reacquiring, CanBeTurnedOff) {
  set("reacquire", "false");
  int found = 0;
  for (unsigned seed = 1; seed <= 3; ++seed) found += run(seed, kBack, kBack + 40).found_at >= 0;
  set("reacquire", "true");
  int found_on = 0;
  for (unsigned seed = 1; seed <= 3; ++seed) found_on += run(seed, kBack, kBack + 40).found_at >= 0;
  EXPECT_GT(found_on, found) << "the search is what finds it";
}

INSTANTIATE_TEST_SUITE_P(Both, Reacquiring, ::testing::Values("swarmtrack", "ragdolltrack"));
