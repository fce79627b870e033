#include "yuv420_to_bgr.h"

#include <algorithm>

#include <opencv2/core/hal/intrin.hpp>

namespace swarmtrack {

namespace {

// The map in fixed point, 13 fractional bits: every coefficient of a YUV matrix (below 4)
// fits 16 bits, so 8 pixels go through one multiply. Each result is within 1 of the exact
// map's (0.7% of them differ on noise; OpenCV's transform route differed on 4%).
constexpr int kBits = 13;

struct FixedMap {
  int y, b_u, g_u, g_v, r_v;  // Y's weight (the same in B, G and R), chroma's
  int b0, g0, r0;             // offsets, with half a unit for rounding
};

FixedMap fixedMap(const cv::Matx34f& m) {
  CV_Assert(m(0, 0) == m(1, 0) && m(1, 0) == m(2, 0) && m(0, 2) == 0.f && m(2, 1) == 0.f);
  const auto q = [](float v) { return cvRound(double(v) * (1 << kBits)); };
  const int half = 1 << (kBits - 1);
  return {q(m(0, 0)), q(m(0, 1)), q(m(1, 1)), q(m(1, 2)), q(m(2, 2)),
          q(m(0, 3)) + half, q(m(1, 3)) + half, q(m(2, 3)) + half};
}

struct Row {
  const uint8_t *y, *u, *v;  // at column 0 of the frame
  int c_step;
};

void scalarPixels(const Row& row, int from, int to, const FixedMap& f, uint8_t* out) {
  for (int x = from; x < to; ++x, out += 3) {
    const int l = f.y * row.y[x], u = row.u[(x / 2) * row.c_step], v = row.v[(x / 2) * row.c_step];
    out[0] = cv::saturate_cast<uint8_t>((l + f.b_u * u + f.b0) >> kBits);
    out[1] = cv::saturate_cast<uint8_t>((l + f.g_u * u + f.g_v * v + f.g0) >> kBits);
    out[2] = cv::saturate_cast<uint8_t>((l + f.r_v * v + f.r0) >> kBits);
  }
}

#if CV_SIMD128
struct Lanes {
  cv::v_int16x8 y, b_u, r_v, g_uv;  // g_uv: (g_u, g_v) pairs, for a dot product with (U, V)
  cv::v_int32x4 b0, g0, r0;
};

Lanes lanesOf(const FixedMap& f) {
  const unsigned g_uv = (unsigned(uint16_t(f.g_v)) << 16) | uint16_t(f.g_u);
  return {cv::v_setall_s16(short(f.y)), cv::v_setall_s16(short(f.b_u)),
          cv::v_setall_s16(short(f.r_v)), cv::v_reinterpret_as_s16(cv::v_setall_u32(g_uv)),
          cv::v_setall_s32(f.b0), cv::v_setall_s32(f.g0), cv::v_setall_s32(f.r0)};
}

// 8 pixels of one channel: chroma terms of 4 samples, each used by two pixels, plus luma.
inline cv::v_int16x8 pixels8(const cv::v_int32x4& chroma, const cv::v_int32x4& luma_lo,
                             const cv::v_int32x4& luma_hi) {
  cv::v_int32x4 lo, hi;
  cv::v_zip(chroma, chroma, lo, hi);
  return cv::v_pack(cv::v_shr<kBits>(luma_lo + lo), cv::v_shr<kBits>(luma_hi + hi));
}

// 16 pixels from column x (even): 16 Y codes, 8 U and 8 V.
void pixels16(const Row& row, int x, const Lanes& k, uint8_t* out) {
  cv::v_uint16x8 y_lo, y_hi;
  cv::v_expand(cv::v_load(row.y + x), y_lo, y_hi);
  cv::v_int32x4 l0, l1, l2, l3;
  cv::v_mul_expand(cv::v_reinterpret_as_s16(y_lo), k.y, l0, l1);
  cv::v_mul_expand(cv::v_reinterpret_as_s16(y_hi), k.y, l2, l3);
  cv::v_int16x8 u, v;
  if (row.c_step == 1) {
    u = cv::v_reinterpret_as_s16(cv::v_load_expand(row.u + x / 2));
    v = cv::v_reinterpret_as_s16(cv::v_load_expand(row.v + x / 2));
  } else {  // NV12: 8 UV pairs, U in the low byte of each
    const cv::v_uint16x8 uv = cv::v_reinterpret_as_u16(cv::v_load(row.u + x));
    u = cv::v_reinterpret_as_s16(uv & cv::v_setall_u16(0xff));
    v = cv::v_reinterpret_as_s16(uv >> 8);
  }
  cv::v_int32x4 b0, b1, r0, r1;
  cv::v_mul_expand(u, k.b_u, b0, b1);
  cv::v_mul_expand(v, k.r_v, r0, r1);
  cv::v_int16x8 uv0, uv1;
  cv::v_zip(u, v, uv0, uv1);
  const cv::v_int32x4 g0 = cv::v_dotprod(uv0, k.g_uv) + k.g0;
  const cv::v_int32x4 g1 = cv::v_dotprod(uv1, k.g_uv) + k.g0;
  b0 += k.b0, b1 += k.b0, r0 += k.r0, r1 += k.r0;
  cv::v_store_interleave(out, cv::v_pack_u(pixels8(b0, l0, l1), pixels8(b1, l2, l3)),
                         cv::v_pack_u(pixels8(g0, l0, l1), pixels8(g1, l2, l3)),
                         cv::v_pack_u(pixels8(r0, l0, l1), pixels8(r1, l2, l3)));
}
#endif

// `rows` rows of `bytes` bytes, `stride` apart: one prefetch per cache line.
template <int kForWriting>
void prefetchRows(const uint8_t* first, size_t stride, int rows, int bytes) {
  for (int j = 0; j < rows; ++j, first += stride)
    for (int k = 0; k < bytes + 63; k += 64)
      __builtin_prefetch(first + std::min(k, bytes - 1), kForWriting);
}

}  // namespace

void prefetchRegion(const Yuv420Planes& p, const cv::Rect& r, const cv::Mat& bgr) {
  const int c_first = r.y / 2, c_rows = (r.y + r.height + 1) / 2 - c_first;
  const int c_x = (r.x / 2) * p.c_step, c_bytes = ((r.x + r.width + 1) / 2) * p.c_step - c_x;
  prefetchRows<0>(p.y + size_t(r.y) * p.y_stride + r.x, p.y_stride, r.height, r.width);
  prefetchRows<0>(p.u + size_t(c_first) * p.c_stride + c_x, p.c_stride, c_rows, c_bytes);
  if (p.c_step == 1)  // I420; NV12's V lies beside U
    prefetchRows<0>(p.v + size_t(c_first) * p.c_stride + c_x, p.c_stride, c_rows, c_bytes);
  prefetchRows<1>(bgr.ptr<uint8_t>(r.y) + 3 * r.x, bgr.step, r.height, 3 * r.width);
}

void yuv420ToBgr(const Yuv420Planes& p, const cv::Rect& r, const cv::Matx34f& m, cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3 && (r & cv::Rect(0, 0, bgr.cols, bgr.rows)) == r);
  const FixedMap f = fixedMap(m);
#if CV_SIMD128
  const Lanes k = lanesOf(f);
#endif
  const int end = r.x + r.width;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const size_t c_row = size_t(y / 2) * p.c_stride;
    const Row row{p.y + size_t(y) * p.y_stride, p.u + c_row, p.v + c_row, p.c_step};
    uint8_t* out = bgr.ptr<uint8_t>(y);  // indexed by frame column, as the planes
    int x = r.x;
    if (x & 1) scalarPixels(row, x, x + 1, f, out + 3 * x), ++x;  // chroma pairs from here
#if CV_SIMD128
    for (; x + 16 <= end; x += 16) pixels16(row, x, k, out + 3 * x);
    // The rest of the row as the last 16 (even) pixels again: writing some twice, with the
    // same values, costs less than the scalar tail.
    const int back = (end - 16) & ~1;
    if (x < end && back >= r.x) pixels16(row, back, k, out + 3 * back), x = back + 16;
#endif
    scalarPixels(row, x, end, f, out + 3 * x);
  }
}

}  // namespace swarmtrack
