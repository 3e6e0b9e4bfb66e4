#pragma once
// The order the DDS adapters deliver a batch of taken samples in. Both vendors' caches
// hand out samples grouped by instance (key): every waiting sample of one key, then
// the next key's (measured with Fast DDS 2.9.1 and Cyclone DDS 0.10.2; conformance
// test WaitingSamplesOfManyKeysArriveInPublicationOrder). A subscriber slower than
// its writers then serves the same key first on every drain and starves the others
// (the risk service under load, one key per ego). The adapters deliver instead in
// publication order: a merge of the per-instance runs by source timestamp.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cooperrisk::bus::detail {

/// Fills `order` with the indices 0..n-1 of a batch as a cache returned it (each
/// instance's samples consecutive, in their own order) in the order to deliver them:
/// repeatedly the next sample of the instance run whose next sample has the earliest
/// source stamp (ties: the earlier run). Each instance keeps its own order whatever
/// its stamps say, so a writer's clock stepping back never reorders its samples.
/// `instance_at(i)` returns something comparable with ==, `stamp_at(i)` an int64.
template <class InstanceAt, class StampAt>
void publication_order(std::size_t n, InstanceAt instance_at, StampAt stamp_at,
                       std::vector<std::size_t>& order) {
  order.clear();
  // Runs of one instance: [begin, end) each, by their next index.
  struct Run {
    std::size_t next;
    std::size_t end;
  };
  std::vector<Run> runs;
  for (std::size_t i = 0; i < n; ++i) {
    if (runs.empty() || !(instance_at(i) == instance_at(runs.back().next))) {
      runs.push_back({i, i + 1});
    } else {
      runs.back().end = i + 1;
    }
  }
  while (order.size() < n) {
    Run* earliest = nullptr;
    std::int64_t earliest_stamp = 0;
    for (Run& run : runs) {
      if (run.next == run.end) continue;
      const std::int64_t stamp = stamp_at(run.next);
      if (earliest == nullptr || stamp < earliest_stamp) {
        earliest = &run;
        earliest_stamp = stamp;
      }
    }
    order.push_back(earliest->next++);
  }
}

}  // namespace cooperrisk::bus::detail
