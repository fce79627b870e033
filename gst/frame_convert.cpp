#include "frame_convert.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "yuv420_to_bgr.h"

namespace swarmtrack {

namespace {

cv::Mat plane(const GstVideoFrame* frame, int index, int type, int comp) {
  return cv::Mat(GST_VIDEO_FRAME_COMP_HEIGHT(frame, comp), GST_VIDEO_FRAME_COMP_WIDTH(frame, comp),
                 type, GST_VIDEO_FRAME_PLANE_DATA(frame, index),
                 size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, index)));
}

// Packed RGB layouts differ only in where R, G and B sit in the pixel. cvtColor's swizzles
// take the common ones 6 times faster than mixChannels (12 against 71 us for a 300 x 300
// region, docs/design/conversion.md#packed-rgb); mixChannels takes the rest (alpha first).
void packedToBgr(const GstVideoFrame* frame, const cv::Mat& src, cv::Mat dst) {
  const int r = GST_VIDEO_FRAME_COMP_POFFSET(frame, 0);
  const int g = GST_VIDEO_FRAME_COMP_POFFSET(frame, 1);
  const int b = GST_VIDEO_FRAME_COMP_POFFSET(frame, 2);
  const bool rgb_order = r == 0 && g == 1 && b == 2, bgr_order = b == 0 && g == 1 && r == 2;
  if (src.channels() == 3 && bgr_order) {
    src.copyTo(dst);
  } else if (src.channels() == 3 && rgb_order) {
    cv::cvtColor(src, dst, cv::COLOR_RGB2BGR);
  } else if (src.channels() == 4 && rgb_order) {
    cv::cvtColor(src, dst, cv::COLOR_RGBA2BGR);
  } else if (src.channels() == 4 && bgr_order) {
    cv::cvtColor(src, dst, cv::COLOR_BGRA2BGR);
  } else {
    const int from_to[] = {b, 0, g, 1, r, 2};
    cv::mixChannels(&src, 1, &dst, 1, from_to, 3);
  }
}

void packedRegion(const GstVideoFrame* frame, const cv::Rect& r, cv::Mat& bgr) {
  const int pstride = GST_VIDEO_FRAME_COMP_PSTRIDE(frame, 0);
  packedToBgr(frame, plane(frame, 0, CV_8UC(pstride), 0)(r), bgr(r));
}

// The affine map from (Y, U, V, 1) codes to (B, G, R) that `c` defines.
cv::Matx34f yuvToBgrMap(const YuvCoding& c) {
  const double kg = 1.0 - c.kr - c.kb;
  const double ys = 255.0 / c.y_scale, cs = 255.0 / c.c_scale;
  const double r_v = 2 * (1 - c.kr) * cs, b_u = 2 * (1 - c.kb) * cs;
  const double g_u = -2 * c.kb * (1 - c.kb) / kg * cs, g_v = -2 * c.kr * (1 - c.kr) / kg * cs;
  const double y0 = -c.y_offset * ys, c0 = -c.c_offset;
  return cv::Matx34f(float(ys), float(b_u), 0.f, float(y0 + b_u * c0),
                     float(ys), float(g_u), float(g_v), float(y0 + (g_u + g_v) * c0),
                     float(ys), 0.f, float(r_v), float(y0 + r_v * c0));
}

Yuv420Planes planesOf(const GstVideoFrame* frame, bool nv12) {
  Yuv420Planes p;
  p.y = static_cast<const uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(frame, 0));
  p.u = static_cast<const uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(frame, 1));
  p.v = nv12 ? p.u + 1 : static_cast<const uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(frame, 2));
  p.y_stride = size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, 0));
  p.c_stride = size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, 1));
  p.c_step = nv12 ? 2 : 1;
  return p;
}

// BT.601 limited range through cvtColor: gather the region (grown to even bounds, edges
// replicated) in the contiguous layout it expects, convert, keep the requested part.
void yuv420ByCvtColor(const GstVideoFrame* frame, const cv::Rect& r, cv::Mat& bgr,
                      ConvertScratch& s, bool nv12) {
  const int x0 = r.x & ~1, y0 = r.y & ~1;
  const int w = r.x + r.width - x0, h = r.y + r.height - y0;
  const int w2 = (w + 1) & ~1, h2 = (h + 1) & ~1;
  cv::Mat scratch = s.i420.continuous(cv::Size(w2, h2 * 3 / 2), CV_8UC1);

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
    cv::Mat converted = s.converted.continuous(cv::Size(w2, h2), CV_8UC3);
    cv::cvtColor(scratch, converted, code);
    converted(cv::Rect(r.x - x0, r.y - y0, r.width, r.height)).copyTo(bgr(r));
  }
}

// YUV 4:2:0 (I420, NV12) in the caps' colorimetry.
void yuv420Region(const GstVideoFrame* frame, const cv::Rect& r, cv::Mat& bgr,
                  ConvertScratch& s, bool nv12) {
  const YuvCoding coding = yuvCoding(&frame->info);
  prefetchRegion(planesOf(frame, nv12), r, bgr);
  if (coding.isBt601Limited())
    yuv420ByCvtColor(frame, r, bgr, s, nv12);
  else  // cvtColor knows only BT.601 limited range
    yuv420ToBgr(planesOf(frame, nv12), r, yuvToBgrMap(coding), bgr);
}

// Gray: the level in every channel, from the caps' range to 0..255.
void grayRegion(const GstVideoFrame* frame, const cv::Rect& r, cv::Mat& bgr,
                ConvertScratch& s) {
  const YuvCoding c = yuvCoding(&frame->info);
  cv::Mat src = plane(frame, 0, CV_8UC1, 0)(r);
  cv::Mat dst = bgr(r);
  if (c.y_offset == 0 && c.y_scale == 255) {
    cv::cvtColor(src, dst, cv::COLOR_GRAY2BGR);
    return;
  }
  const double gain = 255.0 / c.y_scale;
  cv::Mat levels = s.levels.continuous(r.size(), CV_8UC1);
  src.convertTo(levels, CV_8U, gain, -c.y_offset * gain);
  cv::cvtColor(levels, dst, cv::COLOR_GRAY2BGR);
}

// Packed 4:2:2 (YUY2, UYVY): the macropixels covering the region unpacked to 4:4:4, then the
// caps' affine map per pixel (cv::transform), and the region's part kept.
void yuv422Region(const GstVideoFrame* frame, const cv::Rect& r, cv::Mat& bgr,
                  ConvertScratch& s) {
  const int pairs = (GST_VIDEO_FRAME_WIDTH(frame) + 1) / 2;
  const cv::Mat packed(GST_VIDEO_FRAME_HEIGHT(frame), pairs, CV_8UC4,
                       GST_VIDEO_FRAME_PLANE_DATA(frame, 0),
                       size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, 0)));
  const int x0 = r.x & ~1, x1 = std::min(2 * pairs, (r.x + r.width + 1) & ~1);
  const cv::Size unpacked(2 * ((x1 - x0 + 1) / 2), r.height);
  cv::Mat yuv = s.yuv.continuous(unpacked, CV_8UC3);
  cv::Mat out = s.bgr.continuous(unpacked, CV_8UC3);
  unpackYuv422(packed.rowRange(r.y, r.y + r.height), x0, x1,
               yuv422Layout(GST_VIDEO_FRAME_FORMAT(frame)), yuv);
  cv::transform(yuv, out, yuvToBgrMap(yuvCoding(&frame->info)));
  out(cv::Rect(r.x - x0, 0, r.width, r.height)).copyTo(bgr(r));
}

// Samples `region` of the scaled picture from `plane`, whose pixel k covers frame pixels
// [k, k + 1) * step (each axis), into `out` (of the region's size and the plane's type): the
// plane resized bilinearly to `scale` x `step`, read only under the region. BilinearSampler
// rather than cv::resize, which allocates its tables on every call at almost every scale
// (docs/design/conversion.md#scaled-sampler).
void sampleScaled(const cv::Mat& plane, const cv::Rect& region, double scale, cv::Point2d step,
                  cv::Mat& out, BilinearSampler& sampler) {
  sampler.sample(plane, region, scale * step.x, scale * step.y, out);
}

}  // namespace

void frameRegionToScaledBgr(const GstVideoFrame* frame, const cv::Rect& region, double scale,
                            cv::Mat& scaled, ConvertScratch& s) {
  const cv::Rect r = region & cv::Rect(0, 0, scaled.cols, scaled.rows);
  if (r.empty()) return;
  cv::Mat dst = scaled(r);
  const GstVideoFormat format = GST_VIDEO_FRAME_FORMAT(frame);
  const YuvCoding coding = yuvCoding(&frame->info);
  const cv::Point2d whole(1, 1), half(2, 1);
  switch (format) {
    case GST_VIDEO_FORMAT_I420:
    case GST_VIDEO_FORMAT_NV12: {
      // The scaled picture stays 4:2:0: its luma, and its chroma at half that (from even
      // bounds), sampled, then the one-pass kernel.
      const bool nv12 = format == GST_VIDEO_FORMAT_NV12;
      const cv::Rect even(r.x & ~1, r.y & ~1, r.br().x - (r.x & ~1), r.br().y - (r.y & ~1));
      const cv::Rect chroma(even.x / 2, even.y / 2, (even.width + 1) / 2, (even.height + 1) / 2);
      cv::Mat luma = s.planes[0].continuous(even.size(), CV_8UC1);
      sampleScaled(plane(frame, 0, CV_8UC1, 0), even, scale, whole, luma, s.sampler);
      Yuv420Planes p;
      p.y = luma.data;
      p.y_stride = luma.step;
      if (nv12) {  // chroma pixels cover as many frame chroma pixels as luma ones do
        cv::Mat uv = s.packed.continuous(chroma.size(), CV_8UC2);
        sampleScaled(plane(frame, 1, CV_8UC2, 1), chroma, scale, whole, uv, s.sampler);
        p.u = uv.data;
        p.v = p.u + 1;
        p.c_stride = uv.step;
        p.c_step = 2;
      } else {
        cv::Mat u = s.planes[1].continuous(chroma.size(), CV_8UC1);
        cv::Mat v = s.planes[2].continuous(chroma.size(), CV_8UC1);
        sampleScaled(plane(frame, 1, CV_8UC1, 1), chroma, scale, whole, u, s.sampler);
        sampleScaled(plane(frame, 2, CV_8UC1, 2), chroma, scale, whole, v, s.sampler);
        p.u = u.data;
        p.v = v.data;
        p.c_stride = u.step;
        p.c_step = 1;
      }
      cv::Mat into = scaled(even);
      yuv420ToBgr(p, cv::Rect(cv::Point(), even.size()), yuvToBgrMap(coding), into);
      break;
    }
    case GST_VIDEO_FORMAT_YUY2:
    case GST_VIDEO_FORMAT_UYVY: {
      // A macropixel (Y0 U Y1 V) sampled as one: its luma the pair's mean.
      const int pairs = (GST_VIDEO_FRAME_WIDTH(frame) + 1) / 2;
      const cv::Mat macro(GST_VIDEO_FRAME_HEIGHT(frame), pairs, CV_8UC4,
                          GST_VIDEO_FRAME_PLANE_DATA(frame, 0),
                          size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, 0)));
      cv::Mat sampled = s.packed.continuous(r.size(), CV_8UC4);
      sampleScaled(macro, r, scale, half, sampled, s.sampler);
      const Yuv422Layout l = yuv422Layout(format);
      cv::Mat yuv = s.yuv.continuous(r.size(), CV_8UC3);
      for (int y = 0; y < r.height; ++y) {
        const uchar* in = sampled.ptr(y);
        uchar* out = yuv.ptr(y);
        for (int x = 0; x < r.width; ++x, in += 4, out += 3) {
          out[0] = uchar((in[l.y0] + in[l.y1] + 1) / 2);
          out[1] = in[l.u];
          out[2] = in[l.v];
        }
      }
      cv::transform(yuv, dst, yuvToBgrMap(coding));
      break;
    }
    case GST_VIDEO_FORMAT_GRAY8: {
      cv::Mat levels = s.planes[0].continuous(r.size(), CV_8UC1);
      sampleScaled(plane(frame, 0, CV_8UC1, 0), r, scale, whole, levels, s.sampler);
      const double gain = 255.0 / coding.y_scale;
      if (coding.y_offset != 0 || coding.y_scale != 255)
        levels.convertTo(levels, CV_8U, gain, -coding.y_offset * gain);
      cv::cvtColor(levels, dst, cv::COLOR_GRAY2BGR);
      break;
    }
    default: {  // packed RGB in any order
      const int pstride = GST_VIDEO_FRAME_COMP_PSTRIDE(frame, 0);
      cv::Mat sampled = s.packed.continuous(r.size(), CV_8UC(pstride));
      sampleScaled(plane(frame, 0, CV_8UC(pstride), 0), r, scale, whole, sampled, s.sampler);
      packedToBgr(frame, sampled, dst);
      break;
    }
  }
}

Yuv422Layout yuv422Layout(GstVideoFormat format) {
  return format == GST_VIDEO_FORMAT_UYVY ? Yuv422Layout{1, 0, 3, 2} : Yuv422Layout{0, 1, 2, 3};
}

void unpackYuv422(const cv::Mat& rows, int x0, int x1, const Yuv422Layout& l, cv::Mat& yuv) {
  const int pairs = (x1 - x0 + 1) / 2;
  const cv::Mat src = rows.colRange(x0 / 2, x0 / 2 + pairs);
  yuv.create(rows.rows, 2 * pairs, CV_8UC3);
  cv::Mat dst(rows.rows, pairs, CV_8UC(6), yuv.data, yuv.step);  // a pair: Y U V Y U V
  const int from_to[] = {l.y0, 0, l.u, 1, l.v, 2, l.y1, 3, l.u, 4, l.v, 5};
  cv::mixChannels(&src, 1, &dst, 1, from_to, 6);
}

void packYuv422(const cv::Mat& yuv, const cv::Mat& before, int x0, const Yuv422Layout& l,
                cv::Mat rows) {
  const int pairs = yuv.cols / 2;
  for (int y = 0; y < yuv.rows; ++y) {
    const uchar* in = yuv.ptr(y);
    const uchar* was = before.ptr(y);
    uchar* out = rows.ptr(y) + 4 * (x0 / 2);
    for (int k = 0; k < pairs; ++k, in += 6, was += 6, out += 4) {
      const bool first_same = in[0] == was[0] && in[1] == was[1] && in[2] == was[2];
      const bool second_same = in[3] == was[3] && in[4] == was[4] && in[5] == was[5];
      const uchar* chroma = first_same && !second_same ? in + 3 : in;
      out[l.y0] = in[0];
      out[l.y1] = in[3];
      out[l.u] = chroma[1];
      out[l.v] = chroma[2];
    }
  }
}

bool YuvCoding::isBt601Limited() const {
  return kr == 0.299 && kb == 0.114 && y_offset == 16 && y_scale == 219 && c_offset == 128 &&
         c_scale == 224;
}

YuvCoding yuvCoding(const GstVideoInfo* info) {
  YuvCoding c;
  const GstVideoColorimetry& cm = info->colorimetry;
  gdouble kr, kb;
  if (gst_video_color_matrix_get_Kr_Kb(cm.matrix, &kr, &kb)) {
    c.kr = kr;
    c.kb = kb;
  }
  if (cm.range == GST_VIDEO_COLOR_RANGE_0_255) {
    gint offset[GST_VIDEO_MAX_COMPONENTS], scale[GST_VIDEO_MAX_COMPONENTS];
    gst_video_color_range_offsets(cm.range, info->finfo, offset, scale);
    c.y_offset = offset[0];
    c.y_scale = scale[0];
    c.c_offset = offset[1];
    c.c_scale = scale[1];
  }
  return c;
}

void frameRegionToBgr(const GstVideoFrame* frame, const cv::Rect& region, cv::Mat& bgr,
                      ConvertScratch& scratch) {
  const cv::Rect r = region & cv::Rect(0, 0, GST_VIDEO_FRAME_WIDTH(frame),
                                       GST_VIDEO_FRAME_HEIGHT(frame));
  if (r.empty()) return;
  switch (GST_VIDEO_FRAME_FORMAT(frame)) {
    case GST_VIDEO_FORMAT_I420: yuv420Region(frame, r, bgr, scratch, false); break;
    case GST_VIDEO_FORMAT_NV12: yuv420Region(frame, r, bgr, scratch, true); break;
    case GST_VIDEO_FORMAT_YUY2:
    case GST_VIDEO_FORMAT_UYVY: yuv422Region(frame, r, bgr, scratch); break;
    case GST_VIDEO_FORMAT_GRAY8: grayRegion(frame, r, bgr, scratch); break;
    default: packedRegion(frame, r, bgr); break;
  }
}

}  // namespace swarmtrack
