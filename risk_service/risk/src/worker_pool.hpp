#pragma once
// A small fixed pool: run(n, task) calls task(0..n-1) on the pool's threads and the
// caller's, and returns when all are done. Tasks are handed out by an atomic counter,
// so uneven tasks balance, and the caller never waits for a worker that has not joined
// the job yet (on a loaded machine a starved worker simply takes no task). Internal to
// cooperrisk_risk; one run() at a time.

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
  // One run(): lives on the caller's stack until every task is done and no worker holds it.
  struct Job {
    const std::function<void(int)>* task = nullptr;
    int task_count = 0;
    std::atomic<int> next_task{0};
    int tasks_done = 0;  // guarded by mutex_
  };

  void worker_loop();
  static int drain(Job& job);

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  Job* job_ = nullptr;      // the current job, nullptr once it is complete
  int workers_in_job_ = 0;  // workers that took job_ and have not reported back
  std::uint64_t generation_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace cooperrisk::risk::detail
