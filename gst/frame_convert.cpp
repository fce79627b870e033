#include "frame_convert.h"

#include <opencv2/imgproc.hpp>

namespace swarmtrack {

namespace {

cv::Mat plane(const GstVideoFrame* frame, int index, int type, int comp) {
  return cv::Mat(GST_VIDEO_FRAME_COMP_HEIGHT(frame, comp), GST_VIDEO_FRAME_COMP_WIDTH(frame, comp),
                 type, GST_VIDEO_FRAME_PLANE_DATA(frame, index),
                 size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, index)));
}

// Packed RGB layouts differ only in where R, G and B sit in the pixel.
void packedToBgr(const GstVideoFrame* frame, const cv::Rect& r, cv::Mat& bgr) {
  const int pstride = GST_VIDEO_FRAME_COMP_PSTRIDE(frame, 0);
  cv::Mat src = plane(frame, 0, CV_8UC(pstride), 0)(r);
  cv::Mat dst = bgr(r);
  const int from_to[] = {int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 2)), 0,
                         int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 1)), 1,
                         int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 0)), 2};
  cv::mixChannels(&src, 1, &dst, 1, from_to, 3);
}

// YUV 4:2:0 (I420, NV12): gather the region (grown to even bounds, edges replicated) in the
// contiguous layout cvtColor expects, convert, keep the requested part.
void yuv420ToBgr(const GstVideoFrame* frame, const cv::Rect& r, cv::Mat& bgr, cv::Mat& scratch,
                 bool nv12) {
  const int x0 = r.x & ~1, y0 = r.y & ~1;
  const int w = r.x + r.width - x0, h = r.y + r.height - y0;
  const int w2 = (w + 1) & ~1, h2 = (h + 1) & ~1;
  scratch.create(h2 * 3 / 2, w2, CV_8UC1);

  cv::Mat y_src = plane(frame, 0, CV_8UC1, 0)(cv::Rect(x0, y0, w, h));
  cv::Mat y_dst = scratch.rowRange(0, h2);
  cv::copyMakeBorder(y_src, y_dst, 0, h2 - h, 0, w2 - w, cv::BORDER_REPLICATE);

  const int cw_frame = GST_VIDEO_FRAME_COMP_WIDTH(frame, 1);
  const int ch_frame = GST_VIDEO_FRAME_COMP_HEIGHT(frame, 1);
  const cv::Rect c_want(x0 / 2, y0 / 2, w2 / 2, h2 / 2);
  const cv::Rect c_have = c_want & cv::Rect(0, 0, cw_frame, ch_frame);
  const int pad_x = c_want.width - c_have.width, pad_y = c_want.height - c_have.height;
  uchar* chroma = scratch.ptr(h2);
  if (nv12) {
    cv::Mat uv_dst(c_want.height, c_want.width, CV_8UC2, chroma);
    cv::copyMakeBorder(plane(frame, 1, CV_8UC2, 1)(c_have), uv_dst, 0, pad_y, 0, pad_x,
                       cv::BORDER_REPLICATE);
  } else {
    const size_t plane_size = size_t(c_want.width) * c_want.height;
    cv::Mat u_dst(c_want.height, c_want.width, CV_8UC1, chroma);
    cv::Mat v_dst(c_want.height, c_want.width, CV_8UC1, chroma + plane_size);
    cv::copyMakeBorder(plane(frame, 1, CV_8UC1, 1)(c_have), u_dst, 0, pad_y, 0, pad_x,
                       cv::BORDER_REPLICATE);
    cv::copyMakeBorder(plane(frame, 2, CV_8UC1, 2)(c_have), v_dst, 0, pad_y, 0, pad_x,
                       cv::BORDER_REPLICATE);
  }
  const int code = nv12 ? cv::COLOR_YUV2BGR_NV12 : cv::COLOR_YUV2BGR_I420;
  const cv::Rect even(x0, y0, w2, h2);
  if ((even & cv::Rect(0, 0, bgr.cols, bgr.rows)) == even) {
    // Converting the even-aligned superset directly costs less than a temporary.
    cv::Mat dst = bgr(even);
    cv::cvtColor(scratch, dst, code);
  } else {  // the region touches an odd right or bottom edge
    cv::Mat converted;
    cv::cvtColor(scratch, converted, code);
    converted(cv::Rect(r.x - x0, r.y - y0, r.width, r.height)).copyTo(bgr(r));
  }
}

}  // namespace

void frameRegionToBgr(const GstVideoFrame* frame, const cv::Rect& region, cv::Mat& bgr,
                      cv::Mat& scratch) {
  const cv::Rect r = region & cv::Rect(0, 0, GST_VIDEO_FRAME_WIDTH(frame),
                                       GST_VIDEO_FRAME_HEIGHT(frame));
  if (r.empty()) return;
  switch (GST_VIDEO_FRAME_FORMAT(frame)) {
    case GST_VIDEO_FORMAT_I420: yuv420ToBgr(frame, r, bgr, scratch, false); break;
    case GST_VIDEO_FORMAT_NV12: yuv420ToBgr(frame, r, bgr, scratch, true); break;
    default: packedToBgr(frame, r, bgr); break;
  }
}

}  // namespace swarmtrack
