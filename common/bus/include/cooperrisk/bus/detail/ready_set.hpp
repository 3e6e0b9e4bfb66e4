#pragma once
// The hand-off between vendor receive threads and the spinning thread, shared by the
// DDS adapters: a listener marks its reader ready (notify), spin_once() drains the
// ready readers on the node's thread. Samples stay in the DDS reader cache until
// drained, so the cache's history QoS (KEEP_LAST n per key) decides what is seen.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

namespace cooperrisk::bus::detail {

/// A reader that can take and deliver everything it holds.
class Drainable {
 public:
  virtual ~Drainable() = default;
  /// Takes every available sample and runs its callback; returns how many.
  /// Called on the spinning thread only.
  virtual std::size_t drain() = 0;

 private:
  friend class ReadySet;
  bool queued_ = false;  // guarded by the ReadySet mutex
};

class ReadySet {
 public:
  /// Marks `reader` as having data. Any thread; cheap when already marked.
  void notify(Drainable* reader) {
    {
      std::lock_guard lock(mutex_);
      if (reader->queued_) return;
      reader->queued_ = true;
      ready_.push_back(reader);
    }
    cv_.notify_one();
  }

  /// Forgets `reader`; call after its vendor entity is deleted (no more notify).
  /// Safe from a callback running inside drain_ready().
  void remove(Drainable* reader) {
    std::lock_guard lock(mutex_);
    std::erase(ready_, reader);
    for (auto& r : draining_) {
      if (r == reader) r = nullptr;
    }
    reader->queued_ = false;
  }

  /// Drains the readers ready now; when none is, waits up to `timeout` for one.
  /// Returns the number of samples delivered. One spinning thread only.
  std::size_t drain_ready(std::chrono::nanoseconds timeout) {
    {
      std::unique_lock lock(mutex_);
      if (ready_.empty() && timeout.count() > 0) {
        cv_.wait_for(lock, timeout, [this] { return !ready_.empty(); });
      }
      draining_.swap(ready_);
      for (auto* r : draining_) r->queued_ = false;
    }
    std::size_t delivered = 0;
    for (std::size_t i = 0;; ++i) {
      Drainable* reader = nullptr;
      {
        std::lock_guard lock(mutex_);
        if (i >= draining_.size()) {
          draining_.clear();
          break;
        }
        reader = draining_[i];  // null when a callback destroyed it meanwhile
      }
      if (reader != nullptr) delivered += reader->drain();
    }
    return delivered;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Drainable*> ready_;
  std::vector<Drainable*> draining_;  // the batch of the running drain_ready()
};

}  // namespace cooperrisk::bus::detail
