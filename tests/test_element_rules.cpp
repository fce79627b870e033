// GStreamer's rules, for both elements: passthrough without targets, GAP buffers, a new
// stream, exceptions out of the core, refusals the user sees, ids on the overlay and in the
// tracks property, and removing a detection-seeded track.
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "element_fixture.h"
#include "base_types.h"
#include "element_template.h"
#include "entry_guard.h"
#include "swarmtrack/tracker.h"

using namespace swarmtrack;
using namespace swarmtrack::test;

namespace {

class Rules : public ElementTest, public ::testing::WithParamInterface<const char*> {
 protected:
  std::string factory() const override { return GetParam(); }

  // Pushes `in` not writable (another reference held) and with a twin sharing its memory
  // (so any write would have to copy it); true when the very same buffer came out with that
  // memory, i.e. was neither copied nor written.
  bool passesUncopied(GstBuffer* in, GstBuffer** out) {
    GstBuffer* twin = gst_buffer_copy(in);
    GstMemory* shared = gst_buffer_peek_memory(twin, 0);
    gst_buffer_ref(in);
    *out = gst_harness_push_and_pull(h_, in);
    const bool same = *out == in && gst_buffer_peek_memory(*out, 0) == shared;
    gst_buffer_unref(in);
    gst_buffer_unref(twin);
    return same;
  }
  GstBuffer* frame(int t) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    return makeBuffer(bgr, info_, GstClockTime(t) * GST_SECOND / 30);
  }
  std::string endedReason() {
    std::string reason;
    while (GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_ELEMENT)) {
      const GstStructure* s = gst_message_get_structure(m);
      if (gst_structure_has_name(s, message("-ended").c_str()))
        reason = gst_structure_get_string(s, "reason");
      gst_message_unref(m);
    }
    return reason;
  }
  // This element's ROI metas (not the detections that came in), by track id.
  std::map<int, GstVideoRegionOfInterestMeta*> ours(GstBuffer* buf) {
    std::map<int, GstVideoRegionOfInterestMeta*> out;
    for (const auto& [id, m] : roiMetas(buf))
      if (g_quark_to_string(m->roi_type) == name_) out[id] = m;
    return out;
  }
  std::string tracks() {
    gchar* text = nullptr;
    g_object_get(h_->element, "tracks", &text, NULL);
    std::string out = text ? text : "";
    g_free(text);
    return out;
  }
};

}  // namespace

TEST_P(Rules, PassthroughWithoutATarget) {
  set("draw", "box+ids+centroid+particles+trails");
  GstBuffer* out = nullptr;
  EXPECT_TRUE(passesUncopied(frame(0), &out)) << "no target: not even made writable";
  gst_buffer_unref(out);
  set("roi", roiOf(1).c_str());
  EXPECT_FALSE(passesUncopied(frame(1), &out)) << "tracking and drawing: written";
  EXPECT_NE(roiMeta(out), nullptr);
  gst_buffer_unref(out);
  g_signal_emit_by_name(h_->element, "reset");
  EXPECT_TRUE(passesUncopied(frame(2), &out)) << "passthrough again after reset";
  EXPECT_EQ(roiMeta(out), nullptr);
  gst_buffer_unref(out);
  EXPECT_FALSE(gst_base_transform_is_qos_enabled(GST_BASE_TRANSFORM(h_->element)))
      << "every frame is tracked: no QoS dropping";
}

TEST_P(Rules, GapBuffersPassWithoutTracking) {
  set("roi", roiOf(0).c_str());
  for (int t = 0; t < 3; ++t) gst_buffer_unref(push(t));
  GstBuffer* gap = frame(3);
  GST_BUFFER_FLAG_SET(gap, GST_BUFFER_FLAG_GAP);
  GstBuffer* out = nullptr;
  EXPECT_TRUE(passesUncopied(gap, &out)) << "a gap is neither drawn on nor copied";
  EXPECT_EQ(roiMeta(out), nullptr) << "no track meta on a gap";
  EXPECT_TRUE(GST_BUFFER_FLAG_IS_SET(out, GST_BUFFER_FLAG_GAP));
  gst_buffer_unref(out);
  out = push(4);
  ASSERT_NE(roiMeta(out), nullptr) << "the track goes on after the gap";
  EXPECT_EQ(roiMeta(out)->id, 1);
  EXPECT_TRUE(centreInside(roiMeta(out), scene_.box(4)));
  gst_buffer_unref(out);
}

TEST_P(Rules, NewStreamStartsTheTargetsAgain) {
  set("roi", roiOf(0).c_str());
  set("roi-from", "face");
  scene_.setSpeed(1.0);
  for (int t = 0; t < 10; ++t) {
    GstBuffer* in = frame(t);
    gst_buffer_add_video_region_of_interest_meta(in, "face", 250, 180, 40, 40);
    GstBuffer* out = gst_harness_push_and_pull(h_, in);
    EXPECT_EQ(ours(out).size(), 2u) << "the user's target and a detection's, frame " << t;
    gst_buffer_unref(out);
  }
  endedReason();
  ASSERT_TRUE(gst_harness_push_event(h_, gst_event_new_stream_start("the-next-file")));
  GstBuffer* out = push(10);
  const auto metas = roiMetas(out);
  ASSERT_EQ(metas.size(), 1u) << "the detection's track belonged to the last stream";
  const GstVideoRegionOfInterestMeta* m = metas.begin()->second;
  EXPECT_EQ(m->id, 1);
  const cv::Rect2d first = scene_.box(0);
  EXPECT_NEAR(m->x, first.x, 1.0) << "the user's target starts again from its box";
  EXPECT_NEAR(m->y, first.y, 1.0);
  gst_buffer_unref(out);
  EXPECT_EQ(endedReason(), "new-stream");
}

TEST_P(Rules, RemoveTargetEndsADetectionSeededTrack) {
  set("roi-from", "face");
  GstBuffer* in = frame(0);
  const cv::Rect2d b = scene_.box(0);
  gst_buffer_add_video_region_of_interest_meta(in, "face", guint(b.x), guint(b.y),
                                               guint(b.width), guint(b.height));
  GstBuffer* out = gst_harness_push_and_pull(h_, in);
  ASSERT_EQ(ours(out).size(), 1u);
  const guint id = guint(ours(out).begin()->first);
  gst_buffer_unref(out);
  gst_buffer_unref(push(1));
  EXPECT_EQ(tracks().rfind(std::to_string(id) + ":", 0), 0u) << tracks();
  gboolean removed = FALSE;
  g_signal_emit_by_name(h_->element, "remove-target", id, &removed);
  EXPECT_TRUE(removed);
  g_signal_emit_by_name(h_->element, "remove-target", 99u, &removed);
  EXPECT_FALSE(removed) << "no such track";
  endedReason();
  out = push(2);
  EXPECT_EQ(roiMeta(out), nullptr) << "the seeded track ended";
  gst_buffer_unref(out);
  EXPECT_EQ(endedReason(), "removed");
  EXPECT_EQ(tracks(), "");
}

TEST_P(Rules, TracksPropertyListsIdsAndBoxes) {
  set("roi", "10,20,30,40;200,100,20,20");
  EXPECT_EQ(tracks(), "1:10,20,30,40;2:200,100,20,20") << "ids known before the first frame";
  gst_buffer_unref(push(0));
  guint id = 0;
  g_signal_emit_by_name(h_->element, "add-target", 50.0, 50.0, 10.0, 10.0, &id);
  EXPECT_EQ(id, 3u);
  EXPECT_EQ(tracks(), "1:10,20,30,40;2:200,100,20,20;3:50,50,10,10");
}

// roi and tracks notify whenever they change (a signal, a frame that moved the tracks, a
// track that ended), and a removed track leaves tracks at once.
TEST_P(Rules, RoiAndTracksNotifyWhenTheyChange) {
  int roi_notes = 0, tracks_notes = 0;
  // The handler reads the property, as applications do: that would hang if notify came with
  // the object lock held.
  auto count = +[](GObject* element, GParamSpec* pspec, gpointer n) {
    gchar* value = nullptr;
    g_object_get(element, g_param_spec_get_name(pspec), &value, NULL);
    g_free(value);
    ++*static_cast<int*>(n);
  };
  g_signal_connect(h_->element, "notify::roi", G_CALLBACK(count), &roi_notes);
  g_signal_connect(h_->element, "notify::tracks", G_CALLBACK(count), &tracks_notes);
  set("roi", roiOf(0).c_str());
  EXPECT_EQ(roi_notes, 1);
  EXPECT_EQ(tracks_notes, 1);
  gst_buffer_unref(push(0));
  const int after_start = tracks_notes;
  gst_buffer_unref(push(1));
  EXPECT_GT(tracks_notes, after_start) << "the track moved";
  guint id = 0;
  g_signal_emit_by_name(h_->element, "add-target", 200.0, 150.0, 30.0, 30.0, &id);
  EXPECT_EQ(roi_notes, 2) << "add-target changes roi";
  gst_buffer_unref(push(2));
  gboolean removed = FALSE;
  const int before_remove = roi_notes;
  g_signal_emit_by_name(h_->element, "remove-target", id, &removed);
  EXPECT_TRUE(removed);
  EXPECT_EQ(roi_notes, before_remove + 1);
  EXPECT_EQ(tracks().find(std::to_string(id) + ":"), std::string::npos)
      << "a removed track is not listed until the next frame: " << tracks();
  g_signal_emit_by_name(h_->element, "reset");
  EXPECT_EQ(roi_notes, before_remove + 2);
}

// live-tracks, the base's read-only row of its property table: the count of live tracks after
// each frame, notified when a frame or a removed track changes it (not when it stays), and
// refused for writing.
TEST_P(Rules, LiveTracksCountsTheTracksAndNotifies) {
  int notes = 0;
  auto count = +[](GObject* element, GParamSpec*, gpointer n) {
    guint value = 0;
    g_object_get(element, "live-tracks", &value, NULL);  // no object lock held
    ++*static_cast<int*>(n);
  };
  g_signal_connect(h_->element, "notify::live-tracks", G_CALLBACK(count), &notes);
  auto live = [&] {
    guint n = 0;
    g_object_get(h_->element, "live-tracks", &n, NULL);
    return n;
  };
  GParamSpec* spec = g_object_class_find_property(G_OBJECT_GET_CLASS(h_->element), "live-tracks");
  ASSERT_NE(spec, nullptr);
  EXPECT_FALSE(spec->flags & G_PARAM_WRITABLE);
  EXPECT_EQ(live(), 0u);
  set("roi", (roiOf(0) + ";200,150,40,40").c_str());
  EXPECT_EQ(live(), 0u) << "targets set are not live before a frame";
  gst_buffer_unref(push(0));
  EXPECT_EQ(live(), 2u);
  EXPECT_EQ(notes, 1);
  gst_buffer_unref(push(1));
  EXPECT_EQ(notes, 1) << "the count did not change";
  gboolean removed = FALSE;
  g_signal_emit_by_name(h_->element, "remove-target", 1u, &removed);  // leaves at once
  ASSERT_TRUE(removed);
  EXPECT_EQ(live(), 1u);
  EXPECT_EQ(notes, 2);
  gst_buffer_unref(push(2));
  EXPECT_EQ(notes, 2);
  g_signal_emit_by_name(h_->element, "reset");
  gst_buffer_unref(push(3));
  EXPECT_EQ(live(), 0u);
  EXPECT_EQ(notes, 3);
}

// Back to READY no track lives: live-tracks is 0 (notified) and tracks lists the targets as
// they were asked for, to start again from those boxes.
TEST_P(Rules, ReadyLeavesNoLiveTrack) {
  set("roi", "60,40,40,40;200,150,40,40");
  for (int t = 0; t < 5; ++t) gst_buffer_unref(push(t));
  guint n = 0;
  g_object_get(h_->element, "live-tracks", &n, NULL);
  ASSERT_EQ(n, 2u);
  int notes = 0;
  auto count = +[](GObject*, GParamSpec*, gpointer c) { ++*static_cast<int*>(c); };
  g_signal_connect(h_->element, "notify::live-tracks", G_CALLBACK(count), &notes);
  ASSERT_EQ(gst_element_set_state(h_->element, GST_STATE_READY), GST_STATE_CHANGE_SUCCESS);
  g_object_get(h_->element, "live-tracks", &n, NULL);
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(notes, 1);
  gchar* tracks = nullptr;
  g_object_get(h_->element, "tracks", &tracks, NULL);
  EXPECT_STREQ(tracks, "1:60,40,40,40;2:200,150,40,40");
  g_free(tracks);
}

// draw=ids alone: what changes is each track's id, on a dark plate just above its box, in the
// box's colour (green: not lost), with different digits for different ids.
TEST_P(Rules, IdsAreWrittenBesideTheBoxes) {
  const cv::Rect a(60, 60, 40, 40), b(200, 150, 40, 40);
  set("draw", "ids");
  set("roi", "60,60,40,40;200,150,40,40");
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::RNG rng(7);  // textured targets (a flat box would wait, drawn as lost)
  rng.fill(bgr(a), cv::RNG::UNIFORM, 0, 256);
  rng.fill(bgr(b), cv::RNG::UNIFORM, 0, 256);
  GstBuffer* out = gst_harness_push_and_pull(h_, makeBuffer(bgr, info_, 0));
  const cv::Mat drawn = toBgr(out, info_);
  gst_buffer_unref(out);
  cv::Mat changed;
  cv::compare(drawn, bgr, changed, cv::CMP_NE);
  cv::Mat any = changed.reshape(1, changed.rows * changed.cols);
  cv::reduce(any, any, 1, cv::REDUCE_MAX);
  any = any.reshape(1, changed.rows);
  const cv::Rect label_a(a.x, a.y - 20, 24, 20), label_b(b.x, b.y - 20, 24, 20);
  const int in_a = cv::countNonZero(any(label_a)), in_b = cv::countNonZero(any(label_b));
  EXPECT_GT(in_a, 5) << "id 1 above the first box";
  EXPECT_GT(in_b, 5) << "id 2 above the second box";
  EXPECT_EQ(cv::countNonZero(any), in_a + in_b) << "nothing drawn elsewhere";
  // The digits: green strokes on the dark plate.
  std::vector<cv::Mat> channels;
  cv::split(drawn, channels);
  const cv::Mat text = (channels[1] > 150) & (channels[2] < 120);
  const int digits_a = cv::countNonZero(text(label_a)), digits_b = cv::countNonZero(text(label_b));
  EXPECT_GT(digits_a, 5);
  EXPECT_GT(digits_b, 5);
  EXPECT_GT(cv::countNonZero(text(label_a) != text(label_b)), 5) << "different digits";
  const cv::Mat plate = (channels[0] < 30) & (channels[1] < 30) & (channels[2] < 30);
  EXPECT_GT(cv::countNonZero(plate(label_a)), 20) << "a dark plate behind the digits";
}

TEST_P(Rules, RefusedSettingsWarnWhenTheElementJoinsAPipeline) {
  GstElement* e = gst_element_factory_make(name_.c_str(), nullptr);
  gst_util_set_object_arg(G_OBJECT(e), "roi", "10,10,20");  // as gst-launch-1.0 would, first
  GstElement* pipeline = gst_pipeline_new(nullptr);
  gst_bin_add(GST_BIN(pipeline), e);
  GstBus* bus = gst_pipeline_get_bus(GST_PIPELINE(pipeline));
  ASSERT_EQ(gst_element_set_state(pipeline, GST_STATE_READY), GST_STATE_CHANGE_SUCCESS);
  GstMessage* m = gst_bus_pop_filtered(bus, GST_MESSAGE_WARNING);
  ASSERT_NE(m, nullptr) << "the warning reaches the pipeline's bus";
  GError* err = nullptr;
  gst_message_parse_warning(m, &err, nullptr);
  EXPECT_NE(std::string(err->message).find("Ignored roi \"10,10,20\": it has 3 values, not 4"),
            std::string::npos) << err->message;
  g_error_free(err);
  gst_message_unref(m);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(bus);
  gst_object_unref(pipeline);
}

TEST_P(Rules, RefusedAddTargetWarns) {
  set("max-targets", "1");
  guint id = 1;
  g_signal_emit_by_name(h_->element, "add-target", 10.0, 10.0, 0.0, 10.0, &id);
  EXPECT_EQ(id, 0u);
  std::string text;
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("its width is not positive"), std::string::npos) << text;
  g_signal_emit_by_name(h_->element, "add-target", 10.0, 10.0, 10.0, 10.0, &id);
  EXPECT_EQ(id, 1u);
  g_signal_emit_by_name(h_->element, "add-target", 30.0, 10.0, 10.0, 10.0, &id);
  EXPECT_EQ(id, 0u);
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("already 1 track (max-targets is 1)"), std::string::npos) << text;
  // max-targets lowered below what already runs: the message counts what runs.
  set("max-targets", "2");
  g_signal_emit_by_name(h_->element, "add-target", 50.0, 10.0, 10.0, 10.0, &id);
  EXPECT_EQ(id, 2u);
  set("max-targets", "1");
  g_signal_emit_by_name(h_->element, "add-target", 70.0, 10.0, 10.0, 10.0, &id);
  EXPECT_EQ(id, 0u);
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("already 2 tracks (max-targets is 1)"), std::string::npos) << text;
}

TEST_P(Rules, EvenSizesAreRoundedToOddWithAWarning) {
  const char* prop = isSwarm() ? "window" : "template-size";
  set(prop, "8");
  gint value = 0;
  g_object_get(h_->element, prop, &value, NULL);
  EXPECT_EQ(value, 9);
  std::string text;
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find(std::string(prop) + " must be odd"), std::string::npos) << text;
  set(prop, "7");
  EXPECT_FALSE(popWarning(&text)) << "an odd size is taken as it is";
}

TEST_P(Rules, DrawFlagsAreOnlyWhatTheElementDraws) {
  GParamSpec* spec = g_object_class_find_property(G_OBJECT_GET_CLASS(h_->element), "draw");
  ASSERT_NE(spec, nullptr);
  GFlagsClass* flags = G_PARAM_SPEC_FLAGS(spec)->flags_class;
  EXPECT_NE(g_flags_get_value_by_nick(flags, "ids"), nullptr);
  EXPECT_EQ(g_flags_get_value_by_nick(flags, "links") != nullptr, !isSwarm());
  EXPECT_EQ(g_flags_get_value_by_nick(flags, "masses") != nullptr, !isSwarm());
}

// found-threshold below lost-threshold makes no sense (a lost track would count as found
// while still below the lost level): refused with a warning, whichever is set first; a pair
// that makes sense is taken in any order.
TEST_P(Rules, CrossedThresholdsAreRefused) {
  set("lost-threshold", "0.5");
  set("found-threshold", "0.6");  // fine together, though lost 0.5 was above the default found
  set("roi", roiOf(0).c_str());
  gst_buffer_unref(push(0));
  std::string text;
  EXPECT_FALSE(popWarning(&text)) << text;
  set("found-threshold", "0.3");
  gst_buffer_unref(push(1));
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("found-threshold 0.3 is below lost-threshold 0.5"), std::string::npos) << text;
  gdouble lost = 0, found = 0;
  g_object_get(h_->element, "lost-threshold", &lost, "found-threshold", &found, NULL);
  EXPECT_EQ(lost, 0.5);
  EXPECT_EQ(found, 0.6) << "the last pair that made sense";
  gst_buffer_unref(push(2));
  EXPECT_FALSE(popWarning(&text)) << "warned once";
}

// trail-length bounds the path drawn: none at 0, a longer line for more.
TEST_P(Rules, TrailLengthBoundsTheTrail) {
  auto drawn = [&](const char* length) {
    set("roi", "");
    set("draw", "trails");
    set("trail-length", length);
    set("roi", roiOf(0).c_str());
    int changed = 0;
    for (int t = 0; t < 40; ++t) {
      cv::Mat bgr;
      scene_.render(t, bgr);
      GstBuffer* out = gst_harness_push_and_pull(h_, makeBuffer(bgr, info_, GstClockTime(t)));
      if (t == 39) {
        cv::Mat diff;
        cv::absdiff(toBgr(out, info_), bgr, diff);
        changed = cv::countNonZero(diff.reshape(1) > 0);
      }
      gst_buffer_unref(out);
    }
    return changed;
  };
  EXPECT_EQ(drawn("0"), 0);
  const int short_trail = drawn("4"), long_trail = drawn("40");
  EXPECT_GT(short_trail, 0);
  EXPECT_GT(long_trail, 3 * short_trail);
}

// Settings in range that are expected to cost more than a frame lasts at 30 fps warn with the
// expected cost, and again when a later setting more than doubles it; the defaults and
// ordinary changes do not.
TEST_P(Rules, SlowSettingsWarnOnceWithTheirCost) {
  std::string text;
  set(isSwarm() ? "particles" : "search-factor", isSwarm() ? "200" : "5");
  EXPECT_FALSE(popWarning(&text)) << text;
  set(isSwarm() ? "particles" : "template-size", isSwarm() ? "20000" : "63");
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("expected to cost about"), std::string::npos) << text;
  EXPECT_NE(text.find("ms a frame"), std::string::npos) << text;
  set(isSwarm() ? "window" : "search-factor", isSwarm() ? "49" : "6");  // a little dearer
  EXPECT_FALSE(popWarning(&text)) << "not again for a little more: " << text;
  set(isSwarm() ? "window" : "search-factor", isSwarm() ? "101" : "9");  // far dearer
  ASSERT_TRUE(popWarning(&text)) << "again with the new cost";
  EXPECT_NE(text.find(isSwarm() ? "about 245 ms" : "about 578 ms"), std::string::npos) << text;
}

// Frames dropped for QoS would be jumps the per-frame motion models do not expect.
TEST_P(Rules, QosStaysOff) {
  set("qos", "true");
  gboolean qos = TRUE;
  g_object_get(h_->element, "qos", &qos, NULL);
  EXPECT_FALSE(qos);
  set("roi", "10,10,40,40");
  gst_buffer_unref(push(0));
  std::string text;
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("qos=true refused"), std::string::npos) << text;
}

INSTANTIATE_TEST_SUITE_P(Both, Rules, ::testing::Values("swarmtrack", "ragdolltrack"));

// ---- What comes out of the core when it throws ----

namespace swarmtrack::test {

// Where the core throws: in update() (default), its constructor, readRegion() (while the
// element prepares the frame) or particles() (while it publishes the frame).
enum ThrowWhere { kInUpdate, kInConstructor, kInReadRegion, kInParticles };
struct ThrowingParams {
  bool opencv = false;  // throw a cv::Exception (a failure of this frame) or a std::exception
  int where = kInUpdate;
};
bool needsReinit(const ThrowingParams&, const ThrowingParams&) { return false; }
TargetPolicy targetPolicy(const ThrowingParams&) { return {}; }

// Starts fine, then throws on the first update.
class ThrowingTracker : public Tracker {
 public:
  explicit ThrowingTracker(const ThrowingParams& p) : p_(p) {
    if (p_.where == kInConstructor) throw std::runtime_error("no room for the core");
    ++built;
  }
  static inline int built = 0;  // cores built so far
  void init(const cv::Mat&, const cv::Rect2d&) override { started_ = true; }
  Estimate update(const cv::Mat&) override {
    if (p_.where != kInUpdate) return Estimate();
    if (p_.opencv) CV_Error(cv::Error::StsInternal, "the core could not go on");
    throw std::runtime_error("the core ran out of something");
  }
  cv::Rect readRegion(const cv::Size& size) const override {
    if (p_.where == kInReadRegion && started_) throw std::length_error("region too long");
    return cv::Rect(cv::Point(), size);
  }
  void relocate(const cv::Rect2d&) override {}
  void particles(std::vector<ParticleSample>& out) const override {
    if (p_.where == kInParticles) throw std::bad_alloc();
    out.clear();
  }
  const ThrowingParams& params() const { return p_; }
  void setParams(const ThrowingParams& p) { p_ = p; }

 private:
  ThrowingParams p_;
  bool started_ = false;
};

const Property<ThrowingParams> kThrowingProperties[] = {
    {PropertyKind::Boolean, "opencv", "OpenCV", "Throw a cv::Exception", 0, 0, nullptr,
     SWARMTRACK_FIELD(ThrowingParams, opencv)},
    {PropertyKind::Int, "where", "Where", "Where the core throws (ThrowWhere)", 0, 3, nullptr,
     SWARMTRACK_FIELD(ThrowingParams, where)},
};
const ElementInfo<ThrowingParams> kThrowingInfo = {
    "throwingtrack", "GstThrowingtrack", "Throwing tracker", "A core that throws",
    gst_swarmtrack_draw_flags_get_type, 0.4, {}, nullptr, nullptr};
using ThrowingElement =
    TrackerElement<ThrowingTracker, ThrowingParams, kThrowingInfo, kThrowingProperties>;

}  // namespace swarmtrack::test

class Throwing : public ElementTest {
 protected:
  std::string factory() const override {
    static const bool registered = gst_element_register(nullptr, kThrowingInfo.name,
                                                        GST_RANK_NONE, ThrowingElement::type());
    EXPECT_TRUE(registered);
    return kThrowingInfo.name;
  }
};

TEST_F(Throwing, AnExceptionBecomesAnElementError) {
  set("roi", "10,10,40,40");
  gst_buffer_unref(push(0));
  cv::Mat bgr;
  scene_.render(1, bgr);
  EXPECT_EQ(gst_harness_push(h_, makeBuffer(bgr, info_, 1)), GST_FLOW_ERROR);
  GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_ERROR);
  ASSERT_NE(m, nullptr) << "an error on the bus, not a terminate";
  GError* err = nullptr;
  gst_message_parse_error(m, &err, nullptr);
  EXPECT_NE(std::string(err->message).find("the core ran out of something"), std::string::npos)
      << err->message;
  g_error_free(err);
  gst_message_unref(m);
}

// While its box is flat the track waits: its core is built once, not once a frame, and it
// neither starts nor steps (this core would throw).
TEST_F(Throwing, AWaitingTrackBuildsItsCoreOnce) {
  set("roi", "10,10,40,40");
  const int before = ThrowingTracker::built;
  const cv::Mat black(240, 320, CV_8UC3, cv::Scalar::all(0));
  for (int t = 0; t < 10; ++t) {
    GstFlowReturn flow = GST_FLOW_ERROR;
    GstBuffer* in = makeBuffer(black, info_, GstClockTime(t) * GST_SECOND / 30);
    flow = gst_harness_push(h_, in);
    EXPECT_EQ(flow, GST_FLOW_OK) << t;
    gst_buffer_unref(gst_harness_pull(h_));
  }
  EXPECT_EQ(ThrowingTracker::built - before, 1);
}

TEST_F(Throwing, AnOpenCvErrorEndsTheTrackAndBuffersFlow) {
  set("opencv", "true");
  set("roi", "10,10,40,40");
  gst_buffer_unref(push(0));
  GstBuffer* out = push(1);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(roiMeta(out), nullptr);
  gst_buffer_unref(out);
  std::string text;
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("target 1 is dropped"), std::string::npos) << text;
  gchar* roi = nullptr;
  g_object_get(h_->element, "roi", &roi, NULL);
  EXPECT_STREQ(roi, "") << "a failed target leaves the targets: it does not come back";
  g_free(roi);
  out = push(2);
  EXPECT_EQ(roiMeta(out), nullptr);
  gst_buffer_unref(out);
  EXPECT_FALSE(popWarning(&text)) << "warned once";
}

// ---- The exception boundary: every entry from GStreamer ----

namespace {

std::string errorText(GstBus* bus, GstMessageType type) {
  GstMessage* m = gst_bus_pop_filtered(bus, type);
  if (!m) return "";
  GError* err = nullptr;
  if (type == GST_MESSAGE_ERROR) gst_message_parse_error(m, &err, nullptr);
  else gst_message_parse_warning(m, &err, nullptr);
  std::string text = err->message;
  g_error_free(err);
  gst_message_unref(m);
  return text;
}

}  // namespace

// A core whose constructor throws: its track ends through the one path (an -ended message,
// reason "failed", the target gone from roi) and the ERROR stops the stream.
TEST_F(Throwing, ATrackerThatCannotBeBuiltEndsItsTrackAndStopsTheStream) {
  set("where", "1");
  set("roi", "10,10,40,40");
  cv::Mat bgr;
  scene_.render(0, bgr);
  EXPECT_EQ(gst_harness_push(h_, makeBuffer(bgr, info_, 0)), GST_FLOW_ERROR);
  std::string reason, error, warning;
  while (GstMessage* m = gst_bus_pop(bus_)) {
    GError* err = nullptr;
    if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ELEMENT &&
        gst_structure_has_name(gst_message_get_structure(m), "throwingtrack-ended"))
      reason = gst_structure_get_string(gst_message_get_structure(m), "reason");
    if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR) gst_message_parse_error(m, &err, nullptr);
    if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_WARNING) gst_message_parse_warning(m, &err, nullptr);
    if (err) (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR ? error : warning) = err->message;
    if (err) g_error_free(err);
    gst_message_unref(m);
  }
  EXPECT_NE(error.find("no room for the core"), std::string::npos) << error;
  EXPECT_EQ(reason, "failed");
  gchar* roi = nullptr;
  g_object_get(h_->element, "roi", &roi, NULL);
  EXPECT_STREQ(roi, "") << "the target never started: it leaves roi";
  g_free(roi);
  EXPECT_EQ(warning, "") << "no 'buffers keep flowing' warning";
}

// Exceptions from the element's own steps around the core: preparing the frame (the region
// it reads) and publishing it (its particles).
TEST_F(Throwing, AnExceptionWhilePreparingOrPublishingIsAnError) {
  for (const char* where : {"2", "3"}) {
    SCOPED_TRACE(where);
    set("where", where);
    set("roi", "10,10,40,40");
    cv::Mat bgr;
    GstFlowReturn flow = GST_FLOW_OK;
    for (int t = 0; t < 3 && flow == GST_FLOW_OK; ++t) {
      scene_.render(t, bgr);
      flow = gst_harness_push(h_, makeBuffer(bgr, info_, t));
      if (flow == GST_FLOW_OK) gst_buffer_unref(gst_harness_pull(h_));
    }
    EXPECT_EQ(flow, GST_FLOW_ERROR);
    EXPECT_NE(errorText(bus_, GST_MESSAGE_ERROR).find("while tracking a frame"), std::string::npos);
    set("roi", "");
  }
}

// A throw in every other family of entries, through the test seam that every guarded entry
// calls: caps and state changes fail with an ERROR; properties, events and action signals
// warn, and buffers keep flowing.
class Boundary : public ElementTest, public ::testing::WithParamInterface<const char*> {
 protected:
  std::string factory() const override { return GetParam(); }
  void TearDown() override {
    base::setFaultHook(nullptr);
    ElementTest::TearDown();
  }
  static inline base::Entry failing;
  static void failIn(base::Entry entry) {
    failing = entry;
    base::setFaultHook([](base::Entry e) {
      if (e == failing) throw std::runtime_error("injected");
    });
  }
  GstFlowReturn pushFrame(int t) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    const GstFlowReturn flow = gst_harness_push(h_, makeBuffer(bgr, info_, GstClockTime(t)));
    if (flow == GST_FLOW_OK) gst_buffer_unref(gst_harness_pull(h_));
    return flow;
  }
};

TEST_P(Boundary, PropertiesWarnAndTheStreamGoesOn) {
  set("roi", roiOf(0).c_str());
  ASSERT_EQ(pushFrame(0), GST_FLOW_OK);
  failIn(base::Entry::Property);
  g_object_set(h_->element, "lost-threshold", 0.5, "max-targets", 3u, NULL);
  gdouble threshold = -1;
  g_object_get(h_->element, "lost-threshold", &threshold, NULL);
  EXPECT_NE(errorText(bus_, GST_MESSAGE_WARNING).find("while setting or reading a property"),
            std::string::npos);
  base::setFaultHook(nullptr);
  g_object_get(h_->element, "lost-threshold", &threshold, NULL);
  EXPECT_EQ(threshold, 0.25) << "the failed set changed nothing";
  EXPECT_EQ(pushFrame(1), GST_FLOW_OK);
}

TEST_P(Boundary, SignalsWarnAndTheStreamGoesOn) {
  set("roi", roiOf(0).c_str());
  ASSERT_EQ(pushFrame(0), GST_FLOW_OK);
  failIn(base::Entry::Signal);
  guint id = 99;
  g_signal_emit_by_name(h_->element, "add-target", 10.0, 10.0, 20.0, 20.0, &id);
  EXPECT_EQ(id, 0u);
  gboolean removed = TRUE;
  g_signal_emit_by_name(h_->element, "remove-target", 1u, &removed);
  EXPECT_FALSE(removed);
  g_signal_emit_by_name(h_->element, "reset");
  EXPECT_NE(errorText(bus_, GST_MESSAGE_WARNING).find("action signal"), std::string::npos);
  EXPECT_EQ(pushFrame(1), GST_FLOW_OK);
}

TEST_P(Boundary, EventsWarnAndTheStreamGoesOn) {
  set("roi", roiOf(0).c_str());
  ASSERT_EQ(pushFrame(0), GST_FLOW_OK);
  failIn(base::Entry::Event);
  EXPECT_TRUE(gst_harness_push_event(h_, gst_event_new_flush_start()));
  EXPECT_TRUE(gst_harness_push_event(h_, gst_event_new_flush_stop(TRUE)));
  gst_harness_push_upstream_event(h_, gst_navigation_event_new_mouse_button_press(1, 5, 5,
                                                                                 GST_NAVIGATION_MODIFIER_NONE));
  EXPECT_NE(errorText(bus_, GST_MESSAGE_WARNING).find("handling an event"), std::string::npos);
  base::setFaultHook(nullptr);
  GstSegment seg;
  gst_segment_init(&seg, GST_FORMAT_TIME);
  gst_harness_push_event(h_, gst_event_new_segment(&seg));
  EXPECT_EQ(pushFrame(1), GST_FLOW_OK);
}

TEST_P(Boundary, ABufferEntryIsAnErrorNotATerminate) {
  set("roi", roiOf(0).c_str());
  ASSERT_EQ(pushFrame(0), GST_FLOW_OK);
  failIn(base::Entry::Buffer);
  EXPECT_EQ(pushFrame(1), GST_FLOW_ERROR);
  EXPECT_NE(errorText(bus_, GST_MESSAGE_ERROR).find("while tracking a frame"), std::string::npos);
}

TEST_P(Boundary, CapsAndStateChangesFailWithAnError) {
  failIn(base::Entry::Caps);
  set("roi", roiOf(0).c_str());
  gst_harness_set_src_caps_str(h_, capsString(makeInfo(GST_VIDEO_FORMAT_BGRx, 160, 120, false)).c_str());
  EXPECT_NE(pushFrame(0), GST_FLOW_OK);
  EXPECT_NE(errorText(bus_, GST_MESSAGE_ERROR).find("new caps"), std::string::npos);

  failIn(base::Entry::StateChange);
  GstElement* fresh = gst_element_factory_make(GetParam(), nullptr);
  GstBus* bus = gst_bus_new();
  gst_element_set_bus(fresh, bus);
  EXPECT_EQ(gst_element_set_state(fresh, GST_STATE_READY), GST_STATE_CHANGE_FAILURE);
  EXPECT_NE(errorText(bus, GST_MESSAGE_ERROR).find("changing state"), std::string::npos);
  base::setFaultHook(nullptr);
  gst_element_set_state(fresh, GST_STATE_NULL);
  gst_object_unref(fresh);
  gst_object_unref(bus);
}

INSTANTIATE_TEST_SUITE_P(Both, Boundary, ::testing::Values("swarmtrack", "ragdolltrack"));
