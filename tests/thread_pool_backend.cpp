#include "thread_pool_backend.h"

#include <algorithm>
#include <memory>

namespace swarmtrack::test {

namespace {
thread_local int t_index = 0;       // 0: a caller; 1..: the pool's workers
thread_local bool t_in_job = false;  // inside a loop body: a nested loop runs inline
}  // namespace

ThreadPoolBackend::ThreadPoolBackend(int threads)
    : max_threads_(std::max(1, threads)), threads_(max_threads_) {
  for (int i = 1; i < max_threads_; ++i) workers_.emplace_back([this, i] { work(i); });
}

ThreadPoolBackend::~ThreadPoolBackend() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void ThreadPoolBackend::runTasks(std::unique_lock<std::mutex>& lock) {
  while (next_ < tasks_) {
    const int task = next_++;
    FN_parallel_for_body_cb_t body = body_;
    void* data = data_;
    lock.unlock();
    t_in_job = true;
    body(task, task + 1, data);
    t_in_job = false;
    lock.lock();
    if (++finished_ == tasks_) done_.notify_all();
  }
}

void ThreadPoolBackend::work(int index) {
  t_index = index;
  std::unique_lock<std::mutex> lock(m_);
  unsigned seen = 0;  // job_ when the pool was made: a job posted before this thread ran is seen
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || job_ != seen; });
    if (stop_) return;
    seen = job_;
    if (index < threads_) runTasks(lock);
  }
}

void ThreadPoolBackend::parallel_for(int tasks, FN_parallel_for_body_cb_t body, void* data) {
  if (tasks <= 0) return;
  int threads;
  {
    std::lock_guard<std::mutex> lock(m_);
    threads = threads_;
  }
  if (t_in_job || threads <= 1 || tasks == 1) {
    body(0, tasks, data);
    return;
  }
  std::lock_guard<std::mutex> one(one_job_);
  std::unique_lock<std::mutex> lock(m_);
  body_ = body;
  data_ = data;
  tasks_ = tasks;
  next_ = finished_ = 0;
  ++job_;
  wake_.notify_all();
  runTasks(lock);
  done_.wait(lock, [&] { return finished_ == tasks_; });
  tasks_ = 0;
}

int ThreadPoolBackend::getThreadNum() const { return t_index; }

int ThreadPoolBackend::getNumThreads() const {
  std::lock_guard<std::mutex> lock(m_);
  return threads_;
}

int ThreadPoolBackend::setNumThreads(int threads) {
  std::lock_guard<std::mutex> lock(m_);
  const int before = threads_;
  threads_ = threads <= 0 ? max_threads_ : std::min(threads, max_threads_);
  return before;
}

void useThreadPoolBackend() {
  const int cores = int(std::thread::hardware_concurrency());
  cv::parallel::setParallelForBackend(std::make_shared<ThreadPoolBackend>(std::max(2, cores)));
}

}  // namespace swarmtrack::test
