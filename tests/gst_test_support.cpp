#include "gst_test_support.h"

#include "gstragdolltrack.h"
#include "gstswarmtrack.h"

namespace swarmtrack::test {

void registerElements() {
  static bool done = false;
  if (done) return;
  gst_init(nullptr, nullptr);
  gst_element_register(nullptr, "swarmtrack", GST_RANK_NONE, GST_TYPE_SWARMTRACK);
  gst_element_register(nullptr, "ragdolltrack", GST_RANK_NONE, GST_TYPE_RAGDOLLTRACK);
  done = true;
}

GstVideoInfo makeInfo(GstVideoFormat format, int width, int height, bool padded) {
  GstVideoInfo info;
  gst_video_info_set_format(&info, format, width, height);
  GST_VIDEO_INFO_FPS_N(&info) = 30;
  GST_VIDEO_INFO_FPS_D(&info) = 1;
  if (padded) {
    GstVideoAlignment align;
    gst_video_alignment_reset(&align);
    for (guint i = 0; i < GST_VIDEO_MAX_PLANES; ++i) align.stride_align[i] = 63;
    align.padding_right = 3;  // force a stride beyond the row even when it is aligned
    gst_video_info_align(&info, &align);
  }
  return info;
}

static GstVideoInfo bgrInfo(int w, int h) {
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_BGR, w, h);
  GST_VIDEO_INFO_FPS_N(&info) = 30;  // the converter wants equal rates
  GST_VIDEO_INFO_FPS_D(&info) = 1;
  return info;
}

static void convert(const GstVideoInfo& from, GstBuffer* src, const GstVideoInfo& to,
                    GstBuffer* dst) {
  GstVideoFrame in, out;
  ASSERT_TRUE(gst_video_frame_map(&in, &from, src, GST_MAP_READ));
  ASSERT_TRUE(gst_video_frame_map(&out, &to, dst, GST_MAP_WRITE));
  GstVideoConverter* conv = gst_video_converter_new(
      const_cast<GstVideoInfo*>(&from), const_cast<GstVideoInfo*>(&to),
      gst_structure_new("options", GST_VIDEO_CONVERTER_OPT_DITHER_METHOD,
                        GST_TYPE_VIDEO_DITHER_METHOD, GST_VIDEO_DITHER_NONE, NULL));
  gst_video_converter_frame(conv, &in, &out);
  gst_video_converter_free(conv);
  gst_video_frame_unmap(&in);
  gst_video_frame_unmap(&out);
}

static GstBuffer* bgrBuffer(const cv::Mat& bgr, GstVideoInfo* info) {
  *info = bgrInfo(bgr.cols, bgr.rows);
  GstBuffer* buf = gst_buffer_new_allocate(nullptr, info->size, nullptr);
  GstVideoFrame f;
  gst_video_frame_map(&f, info, buf, GST_MAP_WRITE);
  for (int y = 0; y < bgr.rows; ++y)
    memcpy(static_cast<guint8*>(GST_VIDEO_FRAME_PLANE_DATA(&f, 0)) +
               y * GST_VIDEO_FRAME_PLANE_STRIDE(&f, 0),
           bgr.ptr(y), bgr.cols * 3);
  gst_video_frame_unmap(&f);
  return buf;
}

GstBuffer* makeBuffer(const cv::Mat& bgr, const GstVideoInfo& info, GstClockTime pts) {
  GstBuffer* buf = gst_buffer_new_allocate(nullptr, info.size, nullptr);
  gst_buffer_add_video_meta_full(buf, GST_VIDEO_FRAME_FLAG_NONE, GST_VIDEO_INFO_FORMAT(&info),
                                 info.width, info.height, GST_VIDEO_INFO_N_PLANES(&info),
                                 const_cast<gsize*>(info.offset), const_cast<gint*>(info.stride));
  GstVideoInfo src_info;
  GstBuffer* src = bgrBuffer(bgr, &src_info);
  convert(src_info, src, info, buf);
  gst_buffer_unref(src);
  GST_BUFFER_PTS(buf) = pts;
  GST_BUFFER_DURATION(buf) = GST_SECOND / 30;
  return buf;
}

cv::Mat toBgr(GstBuffer* buffer, const GstVideoInfo& info) {
  GstVideoInfo out_info = bgrInfo(info.width, info.height);
  GstBuffer* out = gst_buffer_new_allocate(nullptr, out_info.size, nullptr);
  convert(info, buffer, out_info, out);
  cv::Mat bgr(info.height, info.width, CV_8UC3);
  GstVideoFrame f;
  gst_video_frame_map(&f, &out_info, out, GST_MAP_READ);
  for (int y = 0; y < bgr.rows; ++y)
    memcpy(bgr.ptr(y),
           static_cast<guint8*>(GST_VIDEO_FRAME_PLANE_DATA(&f, 0)) +
               y * GST_VIDEO_FRAME_PLANE_STRIDE(&f, 0),
           bgr.cols * 3);
  gst_video_frame_unmap(&f);
  gst_buffer_unref(out);
  return bgr;
}

std::string capsString(const GstVideoInfo& info) {
  GstCaps* caps = gst_video_info_to_caps(const_cast<GstVideoInfo*>(&info));
  gchar* s = gst_caps_to_string(caps);
  std::string out(s);
  g_free(s);
  gst_caps_unref(caps);
  return out;
}

GstVideoRegionOfInterestMeta* roiMeta(GstBuffer* buffer) {
  return gst_buffer_get_video_region_of_interest_meta(buffer);
}

double roiParam(GstVideoRegionOfInterestMeta* meta, const char* field) {
  GstStructure* s = gst_video_region_of_interest_meta_get_param(meta, "tracking");
  if (!s) return NAN;
  double v = NAN;
  if (gst_structure_get_double(s, field, &v)) return v;
  gboolean b;
  if (gst_structure_get_boolean(s, field, &b)) return b;
  guint u;
  if (gst_structure_get_uint(s, field, &u)) return u;
  return NAN;
}

}  // namespace swarmtrack::test
