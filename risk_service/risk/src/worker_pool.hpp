#pragma once
// A small fixed pool: run(n, task) calls task(0..n-1) on the pool's threads and the
// caller's, and returns when all are done. Tasks are handed out by an atomic counter,
// so uneven tasks balance. Internal to cooperrisk_risk; one run() at a time.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cooperrisk::risk::detail {

class WorkerPool {
 public:
  /// `threads` in total, the caller's included (threads - 1 are started).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void run(int task_count, const std::function<void(int)>& task);

 private:
  void worker_loop();
  void drain();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int)>* task_ = nullptr;
  int task_count_ = 0;
  std::atomic<int> next_task_{0};
  int busy_workers_ = 0;
  std::uint64_t generation_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace cooperrisk::risk::detail
