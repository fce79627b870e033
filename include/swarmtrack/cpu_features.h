// What the processor can run beyond the x86-64 baseline the project is built for. OpenCV's
// universal intrinsics are 128 bits wide outside OpenCV's own build, so the few loops that
// gain from 256-bit vectors have an AVX2 version (`__attribute__((target("avx2")))`, no FMA:
// a multiply then an add rounds as the 128-bit path does) chosen at run time.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SWARMTRACK_HAVE_AVX2_PATHS 1
#include <immintrin.h>
#endif

namespace swarmtrack {

// Whether to take the AVX2 paths: the processor has AVX2 and OPENCV_CPU_DISABLE does not turn
// it off (the tests' *_without_avx2 runs do). Asked once, on first use (never during static
// initialisation).
bool hasAvx2();

}  // namespace swarmtrack
