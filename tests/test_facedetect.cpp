// OpenCV's facedetect upstream of each tracker (roi-from=face): a drawn face that the Haar
// cascade finds starts a track linked to the detection. Skips where facedetect or its
// cascade files are not installed.
#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <string>

namespace {

// A schematic face the frontal-face cascade detects, centred at `c`.
cv::Mat drawnFace(cv::Point c) {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(90, 120, 100));
  cv::ellipse(img, c, {45, 60}, 0, 0, 360, cv::Scalar(150, 175, 215), cv::FILLED);
  cv::GaussianBlur(img, img, {0, 0}, 2);
  for (int s : {-1, 1}) {
    cv::ellipse(img, c + cv::Point(s * 18, -15), {10, 5}, 0, 0, 360, cv::Scalar(40, 40, 40),
                cv::FILLED);
    cv::line(img, c + cv::Point(s * 8, -27), c + cv::Point(s * 30, -29), cv::Scalar(50, 50, 60), 4);
  }
  cv::line(img, c + cv::Point(0, -8), c + cv::Point(-3, 12), cv::Scalar(110, 130, 170), 3);
  cv::ellipse(img, c + cv::Point(0, 28), {16, 6}, 0, 0, 360, cv::Scalar(60, 60, 120), cv::FILLED);
  cv::GaussianBlur(img, img, {0, 0}, 1.5);
  return img;
}

class FaceDetect : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(FaceDetect, FacesStartTracks) {
  gst_init(nullptr, nullptr);
  GstElementFactory* f = gst_element_factory_find("facedetect");
  if (!f) GTEST_SKIP() << "no facedetect (gstreamer1.0-opencv) here";
  gst_object_unref(f);
  if (!g_file_test("/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml",
                   G_FILE_TEST_EXISTS))
    GTEST_SKIP() << "no Haar cascade files (opencv-data) here";
  const std::string line =
      std::string("facedetect display=false ! ") + GetParam() + " roi-from=face draw=0";
  GstHarness* h = gst_harness_new_parse(line.c_str());
  ASSERT_NE(h, nullptr);
  gst_harness_set_src_caps_str(h, "video/x-raw,format=RGB,width=320,height=240,framerate=30/1");
  int tracked = 0, linked = 0;
  for (int t = 0; t < 10; ++t) {
    cv::Mat face;
    cv::cvtColor(drawnFace({150 + t, 120}), face, cv::COLOR_BGR2RGB);  // facedetect takes RGB
    GstBuffer* in = gst_buffer_new_memdup(face.data, face.total() * face.elemSize());
    GST_BUFFER_PTS(in) = GstClockTime(t) * GST_SECOND / 30;
    GstBuffer* out = gst_harness_push_and_pull(h, in);
    ASSERT_NE(out, nullptr);
    gpointer state = nullptr;
    while (GstMeta* m = gst_buffer_iterate_meta_filtered(
               out, &state, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) {
      auto* roi = reinterpret_cast<GstVideoRegionOfInterestMeta*>(m);
      if (g_quark_to_string(roi->roi_type) != std::string(GetParam())) continue;
      ++tracked;
      EXPECT_EQ(roi->id, 1) << "one face, one track";
      const cv::Point2d centre(roi->x + roi->w / 2.0, roi->y + roi->h / 2.0);
      // On the face: inside its ellipse (radii 45 x 60), not on the background.
      const cv::Point2d d = centre - cv::Point2d(150 + t, 120);
      EXPECT_LT(d.x * d.x / (45.0 * 45.0) + d.y * d.y / (60.0 * 60.0), 1.0)
          << "on the face, frame " << t << ": " << centre;
      linked += gst_buffer_get_video_region_of_interest_meta_id(out, roi->parent_id) != nullptr;
    }
    gst_buffer_unref(out);
  }
  EXPECT_GE(tracked, 9) << "tracked from the first detection on";
  EXPECT_GE(linked, 1) << "parent_id names facedetect's meta";
  gst_harness_teardown(h);
}

INSTANTIATE_TEST_SUITE_P(Both, FaceDetect, ::testing::Values("swarmtrack", "ragdolltrack"));
