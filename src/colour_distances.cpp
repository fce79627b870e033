#include "swarmtrack/colour_distances.h"

#include <opencv2/core/hal/intrin.hpp>

namespace swarmtrack {

void colourDistances(const cv::Vec3b* row, int n, const cv::Vec3b& colour, uint16_t* out) {
  int k = 0;
#if CV_SIMD128
  const uint8_t* bytes = row[0].val;
  const cv::v_uint8x16 c0 = cv::v_setall_u8(colour[0]), c1 = cv::v_setall_u8(colour[1]),
                       c2 = cv::v_setall_u8(colour[2]);
  auto sixteen = [&](int at) {
    cv::v_uint8x16 a, b, c;
    cv::v_load_deinterleave(bytes + 3 * at, a, b, c);
    cv::v_uint16x8 a0, a1, b0, b1, d0, d1;
    cv::v_expand(cv::v_absdiff(a, c0), a0, a1);
    cv::v_expand(cv::v_absdiff(b, c1), b0, b1);
    cv::v_expand(cv::v_absdiff(c, c2), d0, d1);
    cv::v_store(out + at, a0 + b0 + d0);
    cv::v_store(out + at + 8, a1 + b1 + d1);
  };
  for (; k + 16 <= n; k += 16) sixteen(k);
  // The rest as the last 16 again: a few written twice, with the same values, cost less than
  // the scalar tail (as many instructions as the vectors before it for a 59-pixel window).
  if (k < n && n >= 16) sixteen(n - 16), k = n;
#endif
  for (; k < n; ++k) out[k] = uint16_t(colourDistance(row[k], colour));
}

}  // namespace swarmtrack
