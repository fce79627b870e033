// The harness fixture of the element tests: an element under a GstHarness with a bus, fed
// frames of a synthetic scene, with helpers for properties, messages and warnings.
#pragma once

#include <map>
#include <string>

#include "gst_test_support.h"
#include "synthetic_scene.h"

namespace swarmtrack::test {

class ElementTest : public ::testing::Test {
 protected:
  virtual std::string factory() const = 0;
  void SetUp() override {
    registerElements();
    name_ = factory();
    h_ = gst_harness_new(name_.c_str());
    bus_ = gst_bus_new();
    gst_element_set_bus(h_->element, bus_);
    setFormat(GST_VIDEO_FORMAT_BGRx, 320, 240);
  }
  void TearDown() override {
    // The tests' notify handlers count into their own stack: the teardown's stop notifies
    // that the tracks are gone, after those are out of scope.
    // (g_signal_handlers_disconnect_matched needs a closure, function or data to match.)
    const guint notify = g_signal_lookup("notify", G_TYPE_OBJECT);
    while (const gulong id = g_signal_handler_find(h_->element, G_SIGNAL_MATCH_ID, notify, 0,
                                                   nullptr, nullptr, nullptr))
      g_signal_handler_disconnect(h_->element, id);
    gst_harness_teardown(h_);
    gst_object_unref(bus_);
  }
  void setFormat(GstVideoFormat f, int w, int ht, bool padded = false) {
    info_ = makeInfo(f, w, ht, padded);
    scene_ = SyntheticScene({w, ht}, {40, 40}, 1);
    gst_harness_set_src_caps_str(h_, capsString(info_).c_str());
  }
  // Pushes frame t of the scene and returns what comes out (owned by the caller).
  GstBuffer* push(int t) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    return gst_harness_push_and_pull(h_, makeBuffer(bgr, info_, t * GST_SECOND / 30));
  }
  // What a flushing seek sends: flush start and stop, then a new segment from `to`.
  void flushingSeek(GstClockTime to = 0) {
    ASSERT_TRUE(gst_harness_push_event(h_, gst_event_new_flush_start()));
    ASSERT_TRUE(gst_harness_push_event(h_, gst_event_new_flush_stop(TRUE)));
    GstSegment seg;
    gst_segment_init(&seg, GST_FORMAT_TIME);
    seg.start = seg.time = to;
    gst_harness_push_event(h_, gst_event_new_segment(&seg));
  }
  void set(const char* prop, const char* value) {
    gst_util_set_object_arg(G_OBJECT(h_->element), prop, value);
  }
  std::string roiOf(int t) {
    const cv::Rect2d b = scene_.box(t);
    return std::to_string(b.x) + "," + std::to_string(b.y) + "," + std::to_string(b.width) +
           "," + std::to_string(b.height);
  }
  // Element messages named `name` waiting on the bus.
  int countMessages(const char* name) {
    int n = 0;
    while (GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_ELEMENT)) {
      if (gst_structure_has_name(gst_message_get_structure(m), name)) ++n;
      gst_message_unref(m);
    }
    return n;
  }
  // Whether one of the element messages waiting on the bus (all taken) is this element's
  // -lost message with `reason`.
  bool lostWithReason(const char* reason) {
    bool seen = false;
    while (GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_ELEMENT)) {
      const GstStructure* st = gst_message_get_structure(m);
      if (gst_structure_has_name(st, message("-lost").c_str()))
        seen |= g_strcmp0(gst_structure_get_string(st, "reason"), reason) == 0;
      gst_message_unref(m);
    }
    return seen;
  }
  // The first of the element messages waiting on the bus (all taken) named `name`; free it
  // with gst_structure_free. Null if none.
  GstStructure* takeMessage(const char* name) {
    GstStructure* found = nullptr;
    while (GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_ELEMENT)) {
      const GstStructure* st = gst_message_get_structure(m);
      if (!found && gst_structure_has_name(st, name)) found = gst_structure_copy(st);
      gst_message_unref(m);
    }
    return found;
  }
  bool popWarning(std::string* text) {
    GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_WARNING);
    if (!m) return false;
    GError* err = nullptr;
    gst_message_parse_warning(m, &err, nullptr);
    *text = err->message;
    g_error_free(err);
    gst_message_unref(m);
    return true;
  }

  std::string message(const char* suffix = "") const { return name_ + suffix; }
  bool isSwarm() const { return name_ == "swarmtrack"; }

  std::string name_;
  GstHarness* h_ = nullptr;
  GstBus* bus_ = nullptr;
  GstVideoInfo info_;
  SyntheticScene scene_;
};

// Tests every element must pass, run for each.
class Element : public ElementTest, public ::testing::WithParamInterface<const char*> {
 protected:
  std::string factory() const override { return GetParam(); }
};

class SwarmElement : public ElementTest {
 protected:
  std::string factory() const override { return "swarmtrack"; }
};

class RagdollElement : public ElementTest {
 protected:
  std::string factory() const override { return "ragdolltrack"; }
};

// Every ROI meta of a buffer, by track id.
inline std::map<int, GstVideoRegionOfInterestMeta*> roiMetas(GstBuffer* buf) {
  std::map<int, GstVideoRegionOfInterestMeta*> out;
  gpointer state = nullptr;
  while (GstMeta* m = gst_buffer_iterate_meta_filtered(buf, &state,
                                                       GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))
    out[reinterpret_cast<GstVideoRegionOfInterestMeta*>(m)->id] =
        reinterpret_cast<GstVideoRegionOfInterestMeta*>(m);
  return out;
}

inline bool centreInside(GstVideoRegionOfInterestMeta* m, const cv::Rect2d& truth) {
  return truth.contains(cv::Point2d(roiParam(m, "centre-x"), roiParam(m, "centre-y")));
}


}  // namespace swarmtrack::test
