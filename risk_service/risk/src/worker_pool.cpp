#include "worker_pool.hpp"

namespace cooperrisk::risk::detail {

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < threads; ++i) threads_.emplace_back([this] { worker_loop(); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::run(int task_count, const std::function<void(int)>& task) {
  Job job;
  job.task = &task;
  job.task_count = task_count;
  {
    const std::lock_guard lock(mutex_);
    job_ = &job;
    ++generation_;
  }
  wake_.notify_all();
  const int done_here = drain(job);
  std::unique_lock lock(mutex_);
  job.tasks_done += done_here;
  done_.wait(lock, [&] { return job.tasks_done == task_count && workers_in_job_ == 0; });
  job_ = nullptr;  // a worker waking up late finds nothing to do
}

void WorkerPool::worker_loop() {
  std::uint64_t seen = 0;
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || (job_ != nullptr && generation_ != seen); });
    if (stopping_) return;
    seen = generation_;
    Job& job = *job_;
    ++workers_in_job_;
    lock.unlock();
    const int done_here = drain(job);
    lock.lock();
    job.tasks_done += done_here;
    --workers_in_job_;
    done_.notify_one();
  }
}

int WorkerPool::drain(Job& job) {
  int done = 0;
  for (int i = job.next_task.fetch_add(1); i < job.task_count; i = job.next_task.fetch_add(1)) {
    (*job.task)(i);
    ++done;
  }
  return done;
}

}  // namespace cooperrisk::risk::detail
