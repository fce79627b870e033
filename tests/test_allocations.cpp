// Once tracking has started the cores allocate nothing per frame: checked by counting every
// malloc-family call made from this process while frames are tracked.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "swarmtrack/ragdoll_tracker.h"
#include "swarmtrack/swarm_tracker.h"
#include "synthetic_scene.h"

// AddressSanitizer owns malloc: under it this test has nothing to count and is skipped.
#if defined(__SANITIZE_ADDRESS__)
#define SWARMTRACK_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SWARMTRACK_UNDER_ASAN 1
#endif
#endif

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void note() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
}
}  // namespace

#ifndef SWARMTRACK_UNDER_ASAN
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
}


// Interposed for the whole test binary (and the libraries it loads).
extern "C" void* malloc(size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  note();
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  note();
  return __libc_realloc(p, n);
}
extern "C" int posix_memalign(void** p, size_t align, size_t n) {
  note();
  *p = __libc_memalign(align, n);
  return *p ? 0 : ENOMEM;
}
extern "C" void* aligned_alloc(size_t align, size_t n) {
  note();
  return __libc_memalign(align, n);
}
extern "C" void* memalign(size_t align, size_t n) {
  note();
  return __libc_memalign(align, n);
}
#endif

using namespace swarmtrack;

namespace {

#ifdef SWARMTRACK_UNDER_ASAN
#define SKIP_UNDER_ASAN() GTEST_SKIP() << "AddressSanitizer replaces malloc"
#else
#define SKIP_UNDER_ASAN() (void)0
#endif

template <class T>
long allocationsWhileTracking(T& tracker, const SyntheticScene& scene, int warm, int frames) {
  std::vector<cv::Mat> f(size_t(warm + frames));
  for (size_t i = 0; i < f.size(); ++i) scene.render(int(i), f[i]);
  tracker.init(f[0], scene.box(0));
  for (int i = 1; i < warm; ++i) tracker.update(f[size_t(i)]);
  allocations = 0;
  counting = true;
  for (int i = warm; i < warm + frames; ++i) tracker.update(f[size_t(i)]);
  counting = false;
  return allocations.load();
}

}  // namespace

TEST(Allocations, CountingWorks) {
  SKIP_UNDER_ASAN();
  counting = true;
  void* p = std::malloc(10);
  counting = false;
  std::free(p);
  EXPECT_EQ(allocations.load(), 1);
}

TEST(Allocations, SwarmTrackerDefaultsAllocateNothingPerFrame) {
  SKIP_UNDER_ASAN();
  SyntheticScene scene({320, 240}, {40, 40}, 2);
  SwarmTracker t;
  EXPECT_EQ(allocationsWhileTracking(t, scene, 20, 100), 0);
}

// The ragdoll resamples its windows with SquareSampler (cv::resize allocates coefficient
// tables at every non-integer scale), transforms its correlation root's features with
// cv::hal::DFT2D plans made at the start (cv::dft allocates on every call), and its view banks
// take their memory at the start: with the default correlation root nothing is allocated per
// frame, while the banks fill or after, on OpenCV's default worker threads. The SSD root's
// distractors still take theirs as they come.
TEST(Allocations, RagdollTrackerAllocatesNothingPerFrame) {
  SKIP_UNDER_ASAN();
  SyntheticScene scene({320, 240}, {60, 60}, 2);
  RagdollParams p;
  p.layout = Layout::DelaunayGrid;
  p.update = UpdatePolicy::None;
  RagdollTracker still(p);
  EXPECT_EQ(allocationsWhileTracking(still, scene, 20, 100), 0);
  p.update = UpdatePolicy::Canonic;
  RagdollTracker updating(p);
  EXPECT_EQ(allocationsWhileTracking(updating, scene, 20, 100), 0) << "while banks fill";
  p.layout = Layout::Salient;  // the default layout
  RagdollTracker salient(p);
  EXPECT_EQ(allocationsWhileTracking(salient, scene, 20, 100), 0);
}

TEST(Allocations, SsdRootAllocatesOnlyWhileItsDistractorsFill) {
  SKIP_UNDER_ASAN();
  SyntheticScene scene({320, 240}, {60, 60}, 2);
  RagdollParams p;
  p.visual = VisualProcess::Ssd;
  p.layout = Layout::DelaunayGrid;
  RagdollTracker t(p);
  // Each distractor slot takes a patch (its pixels and their header) and the list grows:
  // 11 allocations for 4 slots here.
  EXPECT_LE(allocationsWhileTracking(t, scene, 20, 100), 2 * 2 * p.distractors);
  EXPECT_EQ(allocationsWhileTracking(t, scene, 300, 100), 0) << "once they are full";
}
