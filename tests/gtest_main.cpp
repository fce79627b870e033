// The tests' main: GoogleTest's own, and two things it lacks. A binary whose every test
// skipped exits 77, which meson reports as SKIP (GoogleTest exits 0: a pass). With
// SWARMTRACK_NO_SKIPS=1 (CI, where everything a test needs is installed) a skipped test
// fails the binary, so a test that silently stops running is seen. Under ThreadSanitizer,
// OpenCV's loops run on a pool TSan can see (thread_pool_backend.h).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#if defined(__SANITIZE_THREAD__)
#include "thread_pool_backend.h"
#define SWARMTRACK_TEST_POOL 1
#endif

namespace {

class SkipCounter : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (info.result()->Skipped())
      skipped.push_back(std::string(info.test_suite_name()) + "." + info.name());
    else
      ++ran;
  }
  std::vector<std::string> skipped;
  int ran = 0;
};

}  // namespace

int main(int argc, char** argv) {
#ifdef SWARMTRACK_TEST_POOL
  swarmtrack::test::useThreadPoolBackend();
#endif
  ::testing::InitGoogleTest(&argc, argv);
  auto* counter = new SkipCounter;  // owned by the listener list
  ::testing::UnitTest::GetInstance()->listeners().Append(counter);
  const int failed = RUN_ALL_TESTS();
  if (failed) return failed;
  const char* no_skips = std::getenv("SWARMTRACK_NO_SKIPS");
  if (!counter->skipped.empty() && no_skips && std::string(no_skips) == "1") {
    for (const std::string& name : counter->skipped)
      std::fprintf(stderr, "skipped, but SWARMTRACK_NO_SKIPS=1: %s\n", name.c_str());
    return 1;
  }
  if (counter->ran == 0 && !counter->skipped.empty()) return 77;
  return 0;
}
