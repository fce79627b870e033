// Reliability of both elements (GstHarness): stream events, hostile sizes and boxes, a target
// that leaves, and settings changed from another thread while buffers flow. Every buffer that
// comes out is checked for consistent metadata: no NaN, boxes inside the frame, one track id.
#include <atomic>
#include <cmath>
#include <random>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "gst_test_support.h"
#include "synthetic_scene.h"

using namespace swarmtrack;
using namespace swarmtrack::test;

namespace {

// Under ThreadSanitizer every memory access of the core is checked, and under AddressSanitizer
// every allocation is unwound the slow way for LeakSanitizer: the long tests are shortened there.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
constexpr bool kUnderSanitizer = true;
#else
constexpr bool kUnderSanitizer = false;
#endif
#else
constexpr bool kUnderSanitizer = false;
#endif

class Reliability : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    registerElements();
    h_ = gst_harness_new(GetParam());
    bus_ = gst_bus_new();
    gst_element_set_bus(h_->element, bus_);
    set("draw", "box+centroid+particles+trails");
    setFormat(GST_VIDEO_FORMAT_BGRx, 320, 240);
  }
  void TearDown() override {
    gst_harness_teardown(h_);
    gst_object_unref(bus_);
  }
  void set(const char* prop, const char* value) {
    gst_util_set_object_arg(G_OBJECT(h_->element), prop, value);
  }
  void setFormat(GstVideoFormat f, int w, int h) {
    info_ = makeInfo(f, w, h, false);
    gst_harness_set_src_caps_str(h_, capsString(info_).c_str());
  }
  // Frame t of a 320x240 scene, resized to the negotiated size; its true box scaled alike.
  GstBuffer* frame(int t, GstClockTime pts) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    const cv::Size size(GST_VIDEO_INFO_WIDTH(&info_), GST_VIDEO_INFO_HEIGHT(&info_));
    if (size != bgr.size()) cv::resize(bgr, bgr, size, 0, 0, cv::INTER_NEAREST);
    return makeBuffer(bgr, info_, pts);
  }
  cv::Rect2d truth(int t) const {
    const cv::Rect2d b = scene_.box(t);
    const double sx = GST_VIDEO_INFO_WIDTH(&info_) / 320.0;
    const double sy = GST_VIDEO_INFO_HEIGHT(&info_) / 240.0;
    return {b.x * sx, b.y * sy, b.width * sx, b.height * sy};
  }
  std::string roiOf(const cv::Rect2d& b) const {
    return cv::format("%.1f,%.1f,%.1f,%.1f", b.x, b.y, b.width, b.height);
  }
  // Pushes frame t; returns whether it carried a track, after checking what it carried.
  bool pushAndCheck(int t, GstClockTime pts = GST_CLOCK_TIME_NONE) {
    if (pts == GST_CLOCK_TIME_NONE) pts = GstClockTime(t) * GST_SECOND / 30;
    GstBuffer* out = gst_harness_push_and_pull(h_, frame(t, pts));
    EXPECT_NE(out, nullptr) << "frame " << t;
    if (!out) return false;
    const bool tracked = checkMeta(out);
    gst_buffer_unref(out);
    return tracked;
  }
  // Every track's ROI meta and particle meta agree and lie in the frame; returns whether any.
  bool checkMeta(GstBuffer* out) {
    gpointer state = nullptr;
    bool any = false;
    while (GstMeta* m = gst_buffer_iterate_meta_filtered(
               out, &state, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) {
      checkTrack(out, reinterpret_cast<GstVideoRegionOfInterestMeta*>(m));
      any = true;
    }
    if (!any) {
      EXPECT_EQ(gst_buffer_get_swarmtrack_particle_meta(out), nullptr)
          << "particles without a box";
    }
    return any;
  }
  void checkTrack(GstBuffer* out, GstVideoRegionOfInterestMeta* roi) {
    const guint w = guint(GST_VIDEO_INFO_WIDTH(&info_)), h = guint(GST_VIDEO_INFO_HEIGHT(&info_));
    GstSwarmtrackParticleMeta* pm =
        gst_buffer_get_swarmtrack_particle_meta_id(out, guint(roi->id));
    EXPECT_EQ(g_quark_to_string(roi->roi_type), std::string(GetParam()));
    EXPECT_GE(roi->w, 1u);
    EXPECT_GE(roi->h, 1u);
    EXPECT_LE(roi->x + roi->w, w) << "box outside the frame";
    EXPECT_LE(roi->y + roi->h, h) << "box outside the frame";
    for (const char* f : {"confidence", "centre-x", "centre-y", "velocity-x", "velocity-y",
                          "dispersion"})
      EXPECT_TRUE(std::isfinite(roiParam(roi, f))) << f;
    const double conf = roiParam(roi, "confidence");
    EXPECT_TRUE(conf >= 0.0 && conf <= 1.0) << conf;
    EXPECT_TRUE(roiParam(roi, "centre-x") >= 0 && roiParam(roi, "centre-x") <= w);
    EXPECT_TRUE(roiParam(roi, "centre-y") >= 0 && roiParam(roi, "centre-y") <= h);
    EXPECT_NE(pm, nullptr) << "a box without particles";
    if (pm) {
      EXPECT_EQ(guint(roi->id), pm->track_id) << "one frame, one track";
      EXPECT_EQ(pm->estimate.confidence, conf) << "the same estimate in both metas";
      EXPECT_EQ(pm->estimate.centre_x, roiParam(roi, "centre-x"));
      EXPECT_EQ(bool(pm->estimate.lost), bool(roiParam(roi, "lost")));
      // No particles only while a track waits on a featureless box: lost, with no confidence.
      if (pm->n_particles == 0) {
        EXPECT_TRUE(pm->estimate.lost) << "a tracked box without particles";
        EXPECT_EQ(conf, 0.0);
      }
      for (guint i = 0; i < pm->n_particles; ++i) {
        const auto& p = pm->particles[i];
        EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.weight) &&
                    std::isfinite(p.mass));
        EXPECT_TRUE(p.x >= 0 && p.x <= w && p.y >= 0 && p.y <= h) << p.x << "," << p.y;
      }
      for (guint i = 0; i < pm->n_links; ++i) {
        EXPECT_LT(pm->links[i].a, pm->n_particles);
        EXPECT_LT(pm->links[i].b, pm->n_particles);
        EXPECT_TRUE(std::isfinite(pm->links[i].strain));
      }
    }
  }
  std::vector<std::string> drainWarnings() {
    std::vector<std::string> out;
    while (GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_WARNING)) {
      GError* err = nullptr;
      gst_message_parse_warning(m, &err, nullptr);
      out.push_back(err->message);
      g_error_free(err);
      gst_message_unref(m);
    }
    return out;
  }
  int countMessages(const std::string& name) {
    int n = 0;
    while (GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_ELEMENT)) {
      n += gst_structure_has_name(gst_message_get_structure(m), name.c_str());
      gst_message_unref(m);
    }
    return n;
  }
  void newSegment(GstClockTime start) {
    GstSegment seg;
    gst_segment_init(&seg, GST_FORMAT_TIME);
    seg.start = seg.time = start;
    ASSERT_TRUE(gst_harness_push_event(h_, gst_event_new_segment(&seg)));
  }

  GstHarness* h_ = nullptr;
  GstBus* bus_ = nullptr;
  GstVideoInfo info_;
  SyntheticScene scene_{{320, 240}, {40, 40}, 1};
};

const GstVideoFormat kFormats[] = {GST_VIDEO_FORMAT_RGB,  GST_VIDEO_FORMAT_BGR,
                                   GST_VIDEO_FORMAT_RGBx, GST_VIDEO_FORMAT_BGRx,
                                   GST_VIDEO_FORMAT_xRGB, GST_VIDEO_FORMAT_xBGR,
                                   GST_VIDEO_FORMAT_RGBA, GST_VIDEO_FORMAT_BGRA,
                                   GST_VIDEO_FORMAT_ARGB, GST_VIDEO_FORMAT_ABGR,
                                   GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_NV12};

}  // namespace

// Every format to every other one in mid-stream, each time at another size: the track
// follows the picture (the box is rescaled) and every buffer keeps consistent metadata.
TEST_P(Reliability, RenegotiatesBetweenEveryFormatAndSize) {
  set("roi", roiOf(truth(0)).c_str());
  const cv::Size sizes[] = {{320, 240}, {161, 97}, {640, 480}, {33, 17}};
  int t = 0, tracked = 0, pushed = 0;
  for (GstVideoFormat from : kFormats)
    for (GstVideoFormat to : kFormats) {
      if (from == to) continue;
      for (GstVideoFormat f : {from, to}) {
        const cv::Size s = sizes[size_t(t / 2) % 4];
        setFormat(f, s.width, s.height);
        SCOPED_TRACE(cv::format("%s %dx%d", gst_video_format_to_string(f), s.width, s.height));
        tracked += pushAndCheck(t++);
        ++pushed;
      }
    }
  EXPECT_EQ(pushed, 12 * 11 * 2);
  EXPECT_GE(tracked, pushed * 9 / 10) << "the track survives renegotiation";
  for (const std::string& w : drainWarnings()) ADD_FAILURE() << "unexpected warning: " << w;
}

// Down to 1x1 and up to 7680x4320, each reached by renegotiating from 320x240 while tracking:
// where the scaled box is still at least a pixel the track goes on (no warning); where it is
// less than a pixel, one warning names the frame and the track is dropped; buffers always flow.
TEST_P(Reliability, ExtremeSizes) {
  int t = 0;
  for (cv::Size s : {cv::Size(1, 1), cv::Size(2, 2), cv::Size(1, 240), cv::Size(320, 1),
                     cv::Size(7680, 4320), cv::Size(3, 3), cv::Size(161, 97)}) {
    for (GstVideoFormat f : {GST_VIDEO_FORMAT_BGRx, GST_VIDEO_FORMAT_I420}) {
      const std::string where = cv::format("%s %dx%d", gst_video_format_to_string(f),
                                           s.width, s.height);
      SCOPED_TRACE(where);
      setFormat(GST_VIDEO_FORMAT_BGRx, 320, 240);
      set("roi", roiOf(truth(t)).c_str());
      ASSERT_TRUE(pushAndCheck(t++));
      setFormat(f, s.width, s.height);
      const cv::Rect2d scaled = truth(t);  // the box the element rescales to
      const bool followable = scaled.width >= 1 && scaled.height >= 1;
      const int frames = s.area() > 1000000 ? 2 : 4;
      int tracked = 0;
      for (int i = 0; i < frames; ++i) tracked += pushAndCheck(t++);
      const std::vector<std::string> warnings = drainWarnings();
      if (followable) {
        EXPECT_EQ(tracked, frames) << "the scaled box is tracked";
        for (const std::string& w : warnings) ADD_FAILURE() << "unexpected warning: " << w;
      } else {
        EXPECT_EQ(tracked, 0) << "a box under a pixel is not tracked";
        ASSERT_EQ(warnings.size(), 1u) << "one warning, not one per frame";
        EXPECT_NE(warnings[0].find(cv::format("%dx%d frame", s.width, s.height)),
                  std::string::npos) << warnings[0];
      }
    }
  }
}

// A flush in mid-stream (what a flushing seek does) followed by a segment elsewhere in time
// and frames from another place of the scene: tracking goes on from the last box.
TEST_P(Reliability, FlushingSeekInTheMiddle) {
  scene_.setSpeed(0.3);
  set("roi", roiOf(truth(0)).c_str());
  for (int t = 0; t < 20; ++t) ASSERT_TRUE(pushAndCheck(t));
  for (GstClockTime to : {GstClockTime(0), GstClockTime(5 * GST_SECOND), GstClockTime(GST_SECOND / 3)}) {
    ASSERT_TRUE(gst_harness_push_event(h_, gst_event_new_flush_start()));
    ASSERT_TRUE(gst_harness_push_event(h_, gst_event_new_flush_stop(TRUE)));
    newSegment(to);
    for (int t = 20; t < 30; ++t) ASSERT_TRUE(pushAndCheck(t, to + GstClockTime(t - 20) * 33000000));
  }
  // A non-flushing segment update (a segment seek) changes nothing either.
  newSegment(10 * GST_SECOND);
  EXPECT_TRUE(pushAndCheck(30, 10 * GST_SECOND));
  GstBuffer* out = gst_harness_push_and_pull(h_, frame(31, 10 * GST_SECOND + 33000000));
  ASSERT_NE(roiMeta(out), nullptr);
  EXPECT_TRUE(truth(31).contains({roiParam(roiMeta(out), "centre-x"),
                                  roiParam(roiMeta(out), "centre-y")}));
  EXPECT_EQ(roiMeta(out)->id, 1);
  gst_buffer_unref(out);
}

// EOS with no frame at all, with and without caps, then the element goes down cleanly.
TEST_P(Reliability, EosBeforeAnyFrame) {
  set("roi", "10,10,20,20");
  ASSERT_TRUE(gst_harness_push_event(h_, gst_event_new_eos()));
  GstEvent* e = gst_harness_try_pull_event(h_);
  bool eos = false;
  while (e) {
    eos |= GST_EVENT_TYPE(e) == GST_EVENT_EOS;
    gst_event_unref(e);
    e = gst_harness_try_pull_event(h_);
  }
  EXPECT_TRUE(eos);
  EXPECT_EQ(gst_element_set_state(h_->element, GST_STATE_NULL), GST_STATE_CHANGE_SUCCESS);
  // And without caps ever set.
  GstHarness* bare = gst_harness_new(GetParam());
  gst_harness_play(bare);
  EXPECT_TRUE(gst_harness_push_event(bare, gst_event_new_eos()));
  gst_harness_teardown(bare);
}

// Buffers without timestamps and GAP events between frames: tracking and messages go on.
TEST_P(Reliability, BuffersWithoutTimestampsAndGaps) {
  set("roi", roiOf(truth(0)).c_str());
  set("post-messages", "true");
  int tracked = 0;
  for (int t = 0; t < 30; ++t) {
    GstBuffer* in = frame(t, GST_CLOCK_TIME_NONE);
    GST_BUFFER_DTS(in) = GST_BUFFER_DURATION(in) = GST_CLOCK_TIME_NONE;
    GstBuffer* out = gst_harness_push_and_pull(h_, in);
    ASSERT_NE(out, nullptr);
    tracked += checkMeta(out);
    gst_buffer_unref(out);
    if (t % 5 == 4) {
      ASSERT_TRUE(gst_harness_push_event(
          h_, gst_event_new_gap(GstClockTime(t) * GST_SECOND / 30, GST_SECOND / 30)));
    }
  }
  EXPECT_EQ(tracked, 30);
  EXPECT_EQ(countMessages(GetParam()), 30);
  for (const std::string& w : drainWarnings()) ADD_FAILURE() << "unexpected warning: " << w;
}

// A box larger than the frame is clipped to it (no warning: it is still a box in the
// picture) and tracked from there.
TEST_P(Reliability, TargetBoxLargerThanTheFrame) {
  set("roi", "-100,-50,1000,800");
  GstBuffer* out = gst_harness_push_and_pull(h_, frame(0, 0));
  ASSERT_TRUE(checkMeta(out));
  GstVideoRegionOfInterestMeta* m = roiMeta(out);
  EXPECT_EQ(m->x, 0u);
  EXPECT_EQ(m->y, 0u);
  EXPECT_EQ(m->w, 320u) << "clipped to the frame's width";
  EXPECT_EQ(m->h, 240u) << "clipped to the frame's height";
  gst_buffer_unref(out);
  for (int t = 1; t < 10; ++t) ASSERT_TRUE(pushAndCheck(t)) << t;
  for (const std::string& w : drainWarnings()) ADD_FAILURE() << "unexpected warning: " << w;
}

// The object leaves the picture (the frames are a window the object's path crosses) and
// comes back elsewhere: the box never leaves the frame, lost is reported on most frames it is
// away, and once it is back in full view the box is on it again (or says it is lost).
TEST_P(Reliability, TargetLeavesTheFrameAndReturns) {
  const cv::Rect window(0, 0, 200, 240);  // the object's path spans x = 30..290
  info_ = makeInfo(GST_VIDEO_FORMAT_BGR, window.width, window.height, false);
  gst_harness_set_src_caps_str(h_, capsString(info_).c_str());
  auto inView = [&](int t) {
    return (scene_.box(t) & cv::Rect2d(window)).area() == scene_.box(t).area();
  };
  int first = -1;
  for (int t = 0; t < 400 && first < 0; ++t)
    if (inView(t)) first = t;
  ASSERT_GE(first, 0);
  set("roi", roiOf(scene_.box(first)).c_str());
  int lost = 0, outside = 0, back = 0, back_on = 0, back_honest = 0;
  bool has_left = false;
  for (int t = first; t < first + 400; ++t) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    GstBuffer* out =
        gst_harness_push_and_pull(h_, makeBuffer(bgr(window).clone(), info_, GstClockTime(t)));
    ASSERT_NE(out, nullptr);
    ASSERT_TRUE(checkMeta(out)) << "the track goes on while the object is away " << t;
    GstVideoRegionOfInterestMeta* m = roiMeta(out);
    const bool gone = (scene_.box(t) & cv::Rect2d(window)).area() < 1;
    has_left |= gone;
    outside += gone;
    lost += gone && roiParam(m, "lost");
    if (has_left && inView(t)) {
      const cv::Rect2d box(m->x, m->y, m->w, m->h);
      const bool on = (box & scene_.box(t)).area() / (box | scene_.box(t)).area() >= 0.3;
      ++back;
      back_on += on;
      back_honest += on || roiParam(m, "lost");
    }
    gst_buffer_unref(out);
  }
  ASSERT_GT(outside, 10) << "the scene must take the object out of the window";
  ASSERT_GT(back, 10) << "the scene must bring the object back into full view";
  EXPECT_GE(lost, outside * 3 / 4) << "lost while the object is away";
  EXPECT_GE(back_honest, back * 19 / 20) << "once it is back, on it or saying lost";
  // The object comes back far from where it left: re-acquisition finds it.
  EXPECT_GE(back_on, back * 3 / 4) << "on the object again once it is back";
}

// Lost within a bounded number of frames after the target disappears, one lost message, one
// found message when it returns; the thresholds are properties (0 never loses it).
TEST_P(Reliability, LostAndFoundWithinBoundsAndThresholds) {
  constexpr int kHide = 20, kBack = 35, kBound = 12;
  scene_.setSpeed(0.2);
  scene_.hide(kHide, kBack);
  const std::string name = GetParam();
  auto run = [&](const char* lost_threshold, int* lost_at, int* found_at, int* lost_msgs,
                 int* found_msgs) {
    set("lost-threshold", lost_threshold);
    set("roi", roiOf(truth(0)).c_str());
    *lost_at = *found_at = -1;
    *lost_msgs = *found_msgs = 0;
    for (int t = 0; t < kBack + 30; ++t) {
      GstBuffer* out = gst_harness_push_and_pull(h_, frame(t, GstClockTime(t)));
      ASSERT_TRUE(checkMeta(out));
      const bool lost = roiParam(roiMeta(out), "lost");
      if (lost && *lost_at < 0) *lost_at = t;
      if (!lost && *lost_at >= 0 && *found_at < 0) *found_at = t;
      gst_buffer_unref(out);
      while (GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_ELEMENT)) {
        const GstStructure* s = gst_message_get_structure(m);
        *lost_msgs += gst_structure_has_name(s, (name + "-lost").c_str());
        *found_msgs += gst_structure_has_name(s, (name + "-found").c_str());
        gst_message_unref(m);
      }
    }
  };
  int lost_at, found_at, lost_msgs, found_msgs;
  run("0.25", &lost_at, &found_at, &lost_msgs, &found_msgs);
  EXPECT_GE(lost_at, kHide) << "not lost while visible";
  EXPECT_LE(lost_at, kHide + kBound) << "lost within " << kBound << " frames";
  EXPECT_EQ(lost_msgs, 1);
  EXPECT_GE(found_at, kBack);
  EXPECT_LE(found_at, kBack + kBound) << "found within " << kBound << " frames of its return";
  EXPECT_EQ(found_msgs, 1);
  run("0", &lost_at, &found_at, &lost_msgs, &found_msgs);
  EXPECT_EQ(lost_at, -1) << "lost-threshold=0 never loses the target";
  EXPECT_EQ(lost_msgs, 0);
  set("found-threshold", "1");
  run("0.25", &lost_at, &found_at, &lost_msgs, &found_msgs);
  EXPECT_GE(lost_at, kHide);
  EXPECT_EQ(found_msgs, 0) << "found-threshold=1: a confidence never that high, never found";
}

// Each element has its own found-threshold default (measured on its own confidence), and a
// new element starts with it; above the shared lost-threshold, so lost and found do not
// flicker.
TEST_P(Reliability, FoundThresholdIsTheElementsOwn) {
  GObjectClass* klass = G_OBJECT_GET_CLASS(h_->element);
  GParamSpec* found = g_object_class_find_property(klass, "found-threshold");
  GParamSpec* lost = g_object_class_find_property(klass, "lost-threshold");
  ASSERT_NE(found, nullptr);
  ASSERT_NE(lost, nullptr);
  EXPECT_EQ(found->owner_type, G_OBJECT_TYPE(h_->element)) << "installed by the element itself";
  const double found_default = G_PARAM_SPEC_DOUBLE(found)->default_value;
  EXPECT_GT(found_default, G_PARAM_SPEC_DOUBLE(lost)->default_value);
  GstElement* fresh = gst_element_factory_make(GetParam(), nullptr);
  ASSERT_NE(fresh, nullptr);
  double value = -1;
  g_object_get(fresh, "found-threshold", &value, nullptr);
  EXPECT_DOUBLE_EQ(value, found_default);
  g_object_set(fresh, "found-threshold", 0.7, nullptr);
  g_object_get(fresh, "found-threshold", &value, nullptr);
  EXPECT_DOUBLE_EQ(value, 0.7);
  gst_object_unref(fresh);
}

// Another thread changes every writable property of the element to random valid values
// (and sometimes invalid ones), and emits the action signals, at random moments while
// buffers flow: no crash, no race (under ThreadSanitizer), consistent metadata on every buffer.
TEST_P(Reliability, SettingsChangedFromAnotherThread) {
  const int frames = kUnderSanitizer ? 300 : 2000;
  set("roi", roiOf(truth(0)).c_str());
  set("post-messages", "true");
  guint n = 0;
  GParamSpec** specs = g_object_class_list_properties(G_OBJECT_GET_CLASS(h_->element), &n);
  std::vector<GParamSpec*> props;
  for (guint i = 0; i < n; ++i) {
    const GType owner = specs[i]->owner_type;
    if ((specs[i]->flags & G_PARAM_WRITABLE) && owner != GST_TYPE_OBJECT &&
        !(specs[i]->flags & G_PARAM_CONSTRUCT_ONLY))
      props.push_back(specs[i]);
  }
  g_free(specs);
  ASSERT_GT(props.size(), 5u);

  std::atomic<bool> done{false};
  std::atomic<int> changes{0};
  std::thread changer([&] {
    std::mt19937 rng(7);
    auto uniform = [&](double lo, double hi) {
      return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    while (!done) {
      const GParamSpec* p = props[rng() % props.size()];
      GValue v = G_VALUE_INIT;
      g_value_init(&v, p->value_type);
      const GType t = G_PARAM_SPEC_TYPE(p);
      if (t == G_TYPE_PARAM_DOUBLE) {
        const auto* d = G_PARAM_SPEC_DOUBLE(p);
        g_value_set_double(&v, uniform(d->minimum, std::min(d->maximum, d->minimum + 10.0)));
      } else if (t == G_TYPE_PARAM_INT) {
        // Integers within a few times their default (half again under a sanitizer), so
        // particle counts and search windows stay affordable.
        const auto* d = G_PARAM_SPEC_INT(p);
        const int top = kUnderSanitizer ? d->default_value * 3 / 2 : 3 * d->default_value;
        const int hi = std::min(d->maximum, std::max(d->minimum + 4, top));
        g_value_set_int(&v, d->minimum + int(rng() % unsigned(hi - d->minimum + 1)));
      } else if (t == G_TYPE_PARAM_UINT) {
        g_value_set_uint(&v, guint(rng() % 1000));
      } else if (t == G_TYPE_PARAM_BOOLEAN) {
        g_value_set_boolean(&v, rng() % 2);
      } else if (t == G_TYPE_PARAM_ENUM) {
        GEnumClass* e = G_PARAM_SPEC_ENUM(p)->enum_class;
        g_value_set_enum(&v, e->values[rng() % e->n_values].value);
      } else if (t == G_TYPE_PARAM_FLAGS) {
        g_value_set_flags(&v, guint(rng()) & G_PARAM_SPEC_FLAGS(p)->flags_class->mask);
      } else if (t == G_TYPE_PARAM_STRING && std::string(p->name) == "roi") {
        const int kind = int(rng() % 10);
        auto one = [&] {
          return cv::format("%d,%d,%d,%d", int(rng() % 300), int(rng() % 220),
                            5 + int(rng() % 60), 5 + int(rng() % 60));
        };
        const std::string box = kind == 0   ? ""
                                : kind == 1 ? "garbage"
                                : kind == 2 ? "5000,5000,10,10"
                                : kind == 3 ? one() + ";" + one() + ";" + one()
                                            : one();
        g_value_set_string(&v, box.c_str());
      } else {
        g_value_unset(&v);
        continue;
      }
      g_object_set_property(G_OBJECT(h_->element), p->name, &v);
      g_value_unset(&v);
      switch (rng() % 8) {
        case 0: g_signal_emit_by_name(h_->element, "reset"); break;
        case 1:
          g_signal_emit_by_name(h_->element, "set-target", uniform(0, 300), uniform(0, 220),
                                uniform(5, 60), uniform(5, 60));
          break;
        case 2: {
          guint id = 0;
          g_signal_emit_by_name(h_->element, "add-target", uniform(0, 300), uniform(0, 220),
                                uniform(5, 60), uniform(5, 60), &id);
          break;
        }
        case 3: {
          gboolean removed = FALSE;
          g_signal_emit_by_name(h_->element, "remove-target", guint(rng() % 40), &removed);
          break;
        }
        default: break;
      }
      ++changes;
      std::this_thread::sleep_for(std::chrono::microseconds(200 + rng() % 3000));
    }
  });
  int tracked = 0;
  for (int t = 0; t < frames; ++t) {
    tracked += pushAndCheck(t);
    if (HasFailure()) break;
    drainWarnings();  // bad boxes warn: expected here
    countMessages(GetParam());
  }
  done = true;
  changer.join();
  EXPECT_GT(changes.load(), 100);
  EXPECT_GT(tracked, frames / 20) << "tracking between the resets";
  // Whatever state the changes left, a new target is tracked from the next frame on.
  set("roi", roiOf(truth(frames)).c_str());
  for (int t = frames; t < frames + 10; ++t) EXPECT_TRUE(pushAndCheck(t)) << t;
}

// Bad input from the application or upstream: a warning that names it, and buffers flow on.
TEST_P(Reliability, BadInputWarnsAndBuffersFlow) {
  set("roi", roiOf(truth(0)).c_str());
  ASSERT_TRUE(pushAndCheck(0));
  g_signal_emit_by_name(h_->element, "set-target", 10.0, 10.0, 0.0, 20.0);
  g_signal_emit_by_name(h_->element, "set-target", std::nan(""), 10.0, 20.0, 20.0);
  std::vector<std::string> w = drainWarnings();
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("10,10,0,20"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("nan"), std::string::npos) << w[1];
  ASSERT_TRUE(pushAndCheck(1)) << "the target is unchanged";
  // A buffer far smaller than its caps say: warned about, passed on, and the next is tracked.
  GstBuffer* small = gst_buffer_new_allocate(nullptr, 100, nullptr);
  GstBuffer* out = gst_harness_push_and_pull(h_, small);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(roiMeta(out), nullptr);
  gst_buffer_unref(out);
  w = drainWarnings();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("map"), std::string::npos) << w[0];
  EXPECT_TRUE(pushAndCheck(2));
}

INSTANTIATE_TEST_SUITE_P(Both, Reliability, ::testing::Values("swarmtrack", "ragdolltrack"));
