// frameRegionToBgr and Overlay::render on every supported layout, with padded strides and odd
// sizes, against GStreamer's own converter.
#include <opencv2/imgproc.hpp>

#include "frame_convert.h"
#include "gst_test_support.h"
#include "overlay.h"
#include "yuv420_to_bgr.h"
#include "synthetic_scene.h"

using namespace swarmtrack;
using namespace swarmtrack::test;

namespace {

const GstVideoFormat kFormats[] = {
    GST_VIDEO_FORMAT_RGB,  GST_VIDEO_FORMAT_BGR,  GST_VIDEO_FORMAT_RGBx, GST_VIDEO_FORMAT_BGRx,
    GST_VIDEO_FORMAT_xRGB, GST_VIDEO_FORMAT_xBGR, GST_VIDEO_FORMAT_RGBA, GST_VIDEO_FORMAT_BGRA,
    GST_VIDEO_FORMAT_ARGB, GST_VIDEO_FORMAT_ABGR, GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_NV12,
    GST_VIDEO_FORMAT_YUY2, GST_VIDEO_FORMAT_UYVY, GST_VIDEO_FORMAT_GRAY8};

bool isYuv(GstVideoFormat f) {
  return f == GST_VIDEO_FORMAT_I420 || f == GST_VIDEO_FORMAT_NV12 || f == GST_VIDEO_FORMAT_YUY2 ||
         f == GST_VIDEO_FORMAT_UYVY;
}
bool isGray(GstVideoFormat f) { return f == GST_VIDEO_FORMAT_GRAY8; }

struct Case {
  GstVideoFormat format;
  int width, height;
  const char* colorimetry = nullptr;  // as caps give it; none: GStreamer's default for SD
  const char* label = "";
};

std::string name(const ::testing::TestParamInfo<Case>& info) {
  return std::string(gst_video_format_to_string(info.param.format)) + "_" +
         std::to_string(info.param.width) + "x" + std::to_string(info.param.height) +
         info.param.label;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (GstVideoFormat f : kFormats) {
    out.push_back({f, 150, 100});  // width not a multiple of 4, padded strides
    out.push_back({f, 151, 99});   // odd sizes
    if (isYuv(f)) {                // every matrix and range the caps may name
      out.push_back({f, 151, 99, "bt709", "_bt709"});
      out.push_back({f, 150, 100, "bt2020", "_bt2020"});
      out.push_back({f, 150, 100, "1:4:0:0", "_bt601_full"});
      out.push_back({f, 151, 99, "1:3:5:1", "_bt709_full"});
    }
  }
  return out;
}

GstVideoInfo infoFor(const Case& c) {
  GstVideoInfo info = makeInfo(c.format, c.width, c.height, true);
  if (c.colorimetry) {
    EXPECT_TRUE(gst_video_colorimetry_from_string(&info.colorimetry, c.colorimetry));
  }
  return info;
}

class Layouts : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override { registerElements(); }
};

}  // namespace

TEST_P(Layouts, RegionConversionMatchesGStreamer) {
  const Case c = GetParam();
  SyntheticScene scene({c.width, c.height}, {30, 30}, 2);
  cv::Mat bgr;
  scene.render(0, bgr);
  const GstVideoInfo info = infoFor(c);
  GstBuffer* buf = makeBuffer(bgr, info, 0);
  const cv::Mat reference = toBgr(buf, info);  // GStreamer's view of the same buffer

  GstVideoFrame frame;
  ASSERT_TRUE(gst_video_frame_map(&frame, &info, buf, GST_MAP_READ));
  cv::Mat out(c.height, c.width, CV_8UC3, cv::Scalar(0, 0, 0));
  swarmtrack::ConvertScratch scratch;
  // An odd region touching the right and bottom edges.
  const cv::Rect region(13, 7, c.width - 13, c.height - 7);
  frameRegionToBgr(&frame, region, out, scratch);
  gst_video_frame_unmap(&frame);

  cv::Mat diff;
  cv::absdiff(out(region), reference(region), diff);
  const double mean = cv::mean(diff.reshape(1))[0];
  double worst;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  if (isYuv(c.format)) {
    // Chroma upsampling differs between OpenCV and GStreamer at sharp colour edges; a swapped
    // or misplaced plane would be far off (see FlatColoursExact for the strict check).
    EXPECT_LT(mean, 5.0) << "worst " << worst;
  } else {
    EXPECT_EQ(worst, 0.0);
  }
  // Outside the region nothing was written (4:2:0 layouts may round it out to even bounds).
  const int untouched = isYuv(c.format) ? 12 : 13;
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(0, 0, untouched, c.height)).reshape(1)), 0);
  gst_buffer_unref(buf);
}

TEST_P(Layouts, FlatColoursExact) {
  const Case c = GetParam();
  for (const cv::Scalar& colour : {cv::Scalar(200, 30, 60), cv::Scalar(20, 220, 90)}) {
    cv::Mat bgr(c.height, c.width, CV_8UC3, colour);
    const GstVideoInfo info = infoFor(c);
    GstBuffer* buf = makeBuffer(bgr, info, 0);
    GstVideoFrame frame;
    ASSERT_TRUE(gst_video_frame_map(&frame, &info, buf, GST_MAP_READ));
    cv::Mat out(c.height, c.width, CV_8UC3, cv::Scalar(0, 0, 0));
  swarmtrack::ConvertScratch scratch;
    frameRegionToBgr(&frame, cv::Rect(31, 17, 40, 33), out, scratch);
    gst_video_frame_unmap(&frame);
    const cv::Vec3b px = out.at<cv::Vec3b>(30, 50);
    // Gray keeps the colour's luma (as GStreamer codes it) in every channel.
    const cv::Vec3b want = isGray(c.format) ? toBgr(buf, info).at<cv::Vec3b>(30, 50)
                                            : cv::Vec3b(uchar(colour[0]), uchar(colour[1]),
                                                        uchar(colour[2]));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(px[k], want[k], isYuv(c.format) ? 4 : 0) << k;
    gst_buffer_unref(buf);
  }
}

TEST_P(Layouts, OverlayDrawsInTheRightColour) {
  const Case c = GetParam();
  cv::Mat grey(c.height, c.width, CV_8UC3, cv::Scalar(128, 128, 128));
  const GstVideoInfo info = infoFor(c);
  GstBuffer* buf = makeBuffer(grey, info, 0);
  Overlay overlay;
  overlay.rect(cv::Rect2d(20, 20, 60, 40), cv::Scalar(0, 255, 0), 4);   // green (RGB)
  overlay.circle(cv::Point2d(110, 60), 6, cv::Scalar(255, 0, 0), -1);  // red, filled
  GstVideoFrame frame;
  ASSERT_TRUE(gst_video_frame_map(&frame, &info, buf, GST_MAP_READWRITE));
  overlay.render(&frame);
  gst_video_frame_unmap(&frame);
  const cv::Mat out = toBgr(buf, info);
  const cv::Vec3b edge = out.at<cv::Vec3b>(21, 50), inside = out.at<cv::Vec3b>(40, 50),
                  dot = out.at<cv::Vec3b>(60, 110);
  if (isGray(c.format)) {  // the colours' BT.601 luma: green 0.587, red 0.299 of white
    EXPECT_NEAR(edge[1], 0.587 * 255, 2) << "green's level on the box edge";
    EXPECT_NEAR(inside[1], 128, 1) << "untouched inside the box";
    EXPECT_NEAR(dot[1], 0.299 * 255, 2) << "red's level in the dot";
    EXPECT_EQ(edge[0], edge[2]);
    gst_buffer_unref(buf);
    return;
  }
  // In the frame's own matrix and range: a colour coded for another matrix decodes well off.
  const int tolerance = isYuv(c.format) ? 6 : 0;
  if (c.format == GST_VIDEO_FORMAT_YUY2 || c.format == GST_VIDEO_FORMAT_UYVY) {
    // A line one pixel wide on an odd column (a trail) keeps its colour too.
    GstBuffer* lined = makeBuffer(grey, info, 0);
    Overlay line;
    line.line(cv::Point2f(121, 10), cv::Point2f(121, 80), cv::Scalar(255, 0, 0), 1);
    GstVideoFrame f;
    ASSERT_TRUE(gst_video_frame_map(&f, &info, lined, GST_MAP_READWRITE));
    line.render(&f);
    gst_video_frame_unmap(&f);
    const cv::Vec3b on = toBgr(lined, info).at<cv::Vec3b>(40, 121);
    EXPECT_GT(on[2], 160) << "red on the odd column";
    EXPECT_LT(on[1], 90);
    gst_buffer_unref(lined);
  }
  EXPECT_NEAR(edge[1], 255, tolerance) << "green on the box edge";
  EXPECT_NEAR(edge[2], 0, tolerance);
  EXPECT_NEAR(edge[0], 0, tolerance);
  EXPECT_NEAR(inside[1], 128, 3) << "untouched inside the box";
  EXPECT_NEAR(dot[2], 255, tolerance) << "red in the dot";
  EXPECT_NEAR(dot[1], 0, tolerance);
  EXPECT_NEAR(dot[0], 0, tolerance);
  gst_buffer_unref(buf);
}

// A large target's working picture: the frame scaled down, sampled region by region, as
// GStreamer's picture resized bilinearly, and two halves converted apart as the whole.
TEST_P(Layouts, ScaledRegionsMatchTheResizedFrame) {
  const Case c = GetParam();
  SyntheticScene scene({c.width, c.height}, {30, 30}, 2);
  cv::Mat bgr;
  scene.render(0, bgr);
  cv::GaussianBlur(bgr, bgr, cv::Size(0, 0), 2.0);  // what survives a 3x downscale
  const GstVideoInfo info = infoFor(c);
  GstBuffer* buf = makeBuffer(bgr, info, 0);
  const double scale = 1.0 / 3;
  const cv::Size size(int(c.width * scale), int(c.height * scale));
  cv::Mat reference;  // over the frame's whole working pixels
  cv::resize(toBgr(buf, info)(cv::Rect(0, 0, int(size.width / scale), int(size.height / scale))),
             reference, size, 0, 0, cv::INTER_LINEAR);

  GstVideoFrame frame;
  ASSERT_TRUE(gst_video_frame_map(&frame, &info, buf, GST_MAP_READ));
  cv::Mat whole(size, CV_8UC3, cv::Scalar::all(0)), halves(size, CV_8UC3, cv::Scalar::all(0));
  swarmtrack::ConvertScratch scratch;
  frameRegionToScaledBgr(&frame, cv::Rect(cv::Point(), size), scale, whole, scratch);
  // Four quarters split at an odd column and row (4:2:0 regions start on odd rows too).
  const int cx = size.width / 2 | 1, cy = size.height / 2 | 1;
  for (const cv::Rect& q : {cv::Rect(0, 0, cx, cy), cv::Rect(cx, 0, size.width - cx, cy),
                            cv::Rect(0, cy, cx, size.height - cy),
                            cv::Rect(cx, cy, size.width - cx, size.height - cy)})
    frameRegionToScaledBgr(&frame, q, scale, halves, scratch);
  gst_video_frame_unmap(&frame);

  const cv::Rect inner(1, 1, size.width - 2, size.height - 2);  // the edges replicate differently
  cv::Mat diff;
  cv::absdiff(whole(inner), reference(inner), diff);
  // A 4:2:0 working picture is 4:2:0 itself: its chroma at half its resolution, a third
  // of the reference's here; colour edges blur (a swapped or misplaced plane is far off).
  const bool yuv420 = c.format == GST_VIDEO_FORMAT_I420 || c.format == GST_VIDEO_FORMAT_NV12;
  EXPECT_LT(cv::mean(diff.reshape(1))[0], yuv420 ? 8.0 : isYuv(c.format) ? 6.0 : 3.0);
  cv::absdiff(whole, halves, diff);
  double worst;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_EQ(worst, 0.0) << "regions are the whole picture's pixels";
  gst_buffer_unref(buf);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, Layouts, ::testing::ValuesIn(cases()), name);

// The one-pass 4:2:0 kernel against the affine map evaluated exactly, pixel by pixel, on
// noise (every code combination a camera can send), planar and interleaved chroma, on regions
// from odd and even columns, so that the scalar head, the 16-pixel blocks, the last block
// again and the scalar pixels all run. Every region gives exactly the whole frame's pixels:
// the vector and scalar paths agree.
TEST(Yuv420ToBgr, WithinOneOfTheExactMapOnEveryPixel) {
  const cv::Size size(101, 37);
  cv::Mat y(size, CV_8UC1), u((size.height + 1) / 2, (size.width + 1) / 2, CV_8UC1);
  cv::Mat v(u.size(), CV_8UC1), uv;
  cv::RNG rng(17);
  rng.fill(y, cv::RNG::UNIFORM, 0, 256);
  rng.fill(u, cv::RNG::UNIFORM, 0, 256);
  rng.fill(v, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat both[] = {u, v};
  cv::merge(both, 2, uv);
  // BT.709 limited range (Y scaled, every coefficient in use) and BT.601 full range.
  const cv::Matx34f maps[] = {
      {1.164f, 2.112f, 0.f, -289.0f, 1.164f, -0.213f, -0.533f, 77.2f, 1.164f, 0.f, 1.793f, -248.1f},
      {1.f, 1.772f, 0.f, -226.8f, 1.f, -0.344f, -0.714f, 135.5f, 1.f, 0.f, 1.402f, -179.5f}};
  const cv::Rect whole({0, 0}, size);
  const cv::Rect regions[] = {whole, {3, 1, 97, 35}, {2, 1, 90, 35}, {5, 0, 20, 37},
                              {1, 2, 15, 9}, {0, 0, 7, 5}};
  for (const cv::Matx34f& m : maps)
    for (bool nv12 : {false, true}) {
      const Yuv420Planes planes =
          nv12 ? Yuv420Planes{y.data, uv.data, uv.data + 1, y.step, uv.step, 2}
               : Yuv420Planes{y.data, u.data, v.data, y.step, u.step, 1};
      const char* format = nv12 ? "NV12" : "I420";
      cv::Mat all(size, CV_8UC3, cv::Scalar::all(0));
      yuv420ToBgr(planes, whole, m, all);
      int differ = 0, worst = 0;
      for (int r = 0; r < size.height; ++r)
        for (int c = 0; c < size.width; ++c) {
          const float l = y.at<uchar>(r, c), cu = u.at<uchar>(r / 2, c / 2),
                      cv_ = v.at<uchar>(r / 2, c / 2);
          for (int k = 0; k < 3; ++k) {
            const int exact =
                cv::saturate_cast<uchar>(m(k, 0) * l + m(k, 1) * cu + m(k, 2) * cv_ + m(k, 3));
            const int d = std::abs(all.at<cv::Vec3b>(r, c)[k] - exact);
            worst = std::max(worst, d);
            differ += d != 0;
          }
        }
      EXPECT_LE(worst, 1) << format;
      EXPECT_LT(differ, 0.02 * size.area() * 3) << format;
      for (const cv::Rect& region : regions) {
        cv::Mat out(size, CV_8UC3, cv::Scalar::all(0));
        yuv420ToBgr(planes, region, m, out);
        EXPECT_EQ(cv::norm(out(region), all(region), cv::NORM_INF), 0.0) << format << region;
        out(region).setTo(cv::Scalar::all(0));
        EXPECT_EQ(cv::countNonZero(out.reshape(1)), 0) << "wrote outside " << region;
      }
    }
}
