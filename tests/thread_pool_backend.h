// OpenCV's parallel_for_ on a pool of std::threads, for the ThreadSanitizer build: OpenCV's
// own TBB pool is not instrumented, so TSan cannot see its hand-offs (false races) and its
// spinning workers crawl. Here every hand-off is a std::mutex and condition variable, which
// TSan sees, and the loop bodies (the core's, instrumented) run on real worker threads.
#pragma once

#include <opencv2/core/parallel/parallel_backend.hpp>

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace swarmtrack::test {

class ThreadPoolBackend : public cv::parallel::ParallelForAPI {
 public:
  explicit ThreadPoolBackend(int threads);  // the caller and threads - 1 workers
  ~ThreadPoolBackend() override;
  void parallel_for(int tasks, FN_parallel_for_body_cb_t body, void* data) override;
  int getThreadNum() const override;
  int getNumThreads() const override;
  int setNumThreads(int threads) override;
  const char* getName() const override { return "swarmtrack-test-threads"; }

 private:
  void work(int index);
  // Runs tasks of the current job until none is left; `lock` is held on entry and exit.
  void runTasks(std::unique_lock<std::mutex>& lock);

  const int max_threads_;
  int threads_;
  std::mutex one_job_;  // one parallel_for at a time, from whichever thread calls it
  mutable std::mutex m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  FN_parallel_for_body_cb_t body_ = nullptr;
  void* data_ = nullptr;
  int tasks_ = 0, next_ = 0, finished_ = 0;
  unsigned job_ = 0;
  bool stop_ = false;
};

// Installs the pool as OpenCV's parallel_for_ backend, with as many threads as cores (at
// least 2, so there is always a worker beside the caller).
void useThreadPoolBackend();

}  // namespace swarmtrack::test
