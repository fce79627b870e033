// What the elements say about their own tracks when there is nothing to see (issue 17):
// frames that turn black, uniform or to noise under the target are flagged lost within a few
// frames, and a box set on a featureless region warns and waits for something to track,
// without the ragdoll sliding or shrinking.
#include <opencv2/imgproc.hpp>
#include <random>

#include "element_fixture.h"

using namespace swarmtrack;
using namespace swarmtrack::test;

namespace {

class Confidence : public ElementTest, public ::testing::WithParamInterface<const char*> {
 protected:
  std::string factory() const override { return GetParam(); }
  GstBuffer* pushImage(const cv::Mat& bgr, int t) {
    return gst_harness_push_and_pull(h_, makeBuffer(bgr, info_, GstClockTime(t) * GST_SECOND / 30));
  }
};

enum class Blank { Black, Uniform, Noise };

cv::Mat blank(Blank kind, int t) {
  cv::Mat out(240, 320, CV_8UC3, cv::Scalar::all(kind == Blank::Uniform ? 128 : 0));
  if (kind == Blank::Noise) {
    cv::RNG rng(unsigned(1000 + t));
    rng.fill(out, cv::RNG::UNIFORM, 0, 256);
  }
  return out;
}

}  // namespace

TEST_P(Confidence, BlankFramesUnderTheTargetAreLostWithinFiveFrames) {
  for (Blank kind : {Blank::Black, Blank::Uniform, Blank::Noise}) {
    g_signal_emit_by_name(h_->element, "reset");
    set("roi", roiOf(0).c_str());
    for (int t = 0; t < 30; ++t) gst_buffer_unref(push(t));
    int first_lost = -1, lost = 0;
    double confidence_sum = 0;
    for (int t = 30; t < 60; ++t) {
      GstBuffer* out = pushImage(blank(kind, t), t);
      GstVideoRegionOfInterestMeta* m = roiMeta(out);
      ASSERT_NE(m, nullptr);
      const bool is_lost = roiParam(m, "lost") != 0;
      if (is_lost && first_lost < 0) first_lost = t;
      lost += is_lost;
      confidence_sum += roiParam(m, "confidence");
      gst_buffer_unref(out);
    }
    const char* name = kind == Blank::Black ? "black" : kind == Blank::Uniform ? "uniform" : "noise";
    EXPECT_GE(first_lost, 30) << name;
    EXPECT_LE(first_lost, 35) << name << ": lost within 5 frames";
    EXPECT_GE(lost, 25) << name << ": and stays lost";
    EXPECT_LT(confidence_sum / 30, 0.1) << name << ": with almost no confidence";
  }
}

// A box set on black frames (a fade-in): one warning, the box stays where it was set (no
// sliding, no shrinking), lost with no confidence; once the picture has texture the track
// starts there, with a found message, and follows the object.
TEST_P(Confidence, AFeaturelessBoxWarnsAndWaits) {
  const cv::Rect2d box = scene_.box(0);
  set("roi", roiOf(0).c_str());
  for (int t = 0; t < 20; ++t) {
    GstBuffer* out = pushImage(blank(Blank::Black, t), t);
    GstVideoRegionOfInterestMeta* m = roiMeta(out);
    ASSERT_NE(m, nullptr) << t;
    EXPECT_NEAR(m->x, box.x, 1.0) << t;
    EXPECT_NEAR(m->y, box.y, 1.0) << t;
    EXPECT_NEAR(m->w, box.width, 1.0) << t;
    EXPECT_NEAR(m->h, box.height, 1.0) << t;
    EXPECT_EQ(roiParam(m, "lost"), 1.0) << t;
    EXPECT_EQ(roiParam(m, "confidence"), 0.0) << t;
    gst_buffer_unref(out);
  }
  std::string text;
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("nothing to track in the target box"), std::string::npos) << text;
  EXPECT_FALSE(popWarning(&text)) << "warned once: " << text;
  countMessages("");
  // The scene fades in with the object where the box was set.
  int inside = 0, found_messages = 0;
  for (int t = 20; t < 60; ++t) {
    cv::Mat bgr;
    scene_.render(t - 20, bgr);
    GstBuffer* out = pushImage(bgr, t);
    if (t == 20) found_messages = countMessages(message("-found").c_str());
    GstVideoRegionOfInterestMeta* m = roiMeta(out);
    ASSERT_NE(m, nullptr);
    inside += centreInside(m, scene_.box(t - 20)) && roiParam(m, "lost") == 0.0;
    gst_buffer_unref(out);
  }
  EXPECT_EQ(found_messages, 1) << "found once there is something to track";
  EXPECT_GE(inside, 38) << "then on the object and not lost";
}

INSTANTIATE_TEST_SUITE_P(Both, Confidence, ::testing::Values("swarmtrack", "ragdolltrack"));
