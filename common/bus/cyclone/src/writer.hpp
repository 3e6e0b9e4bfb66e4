#pragma once
// A Publisher's Cyclone data writer.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "cooperrisk/bus/bus.hpp"
#include "entity.hpp"
#include "participant.hpp"
#include "type_support.hpp"

namespace cooperrisk::bus::cyclone {

class Writer final : public detail::ErasedWriter {
 public:
  /// Creates the data writer of `spec` (throws std::runtime_error on failure).
  Writer(std::shared_ptr<Participant> participant, const detail::TopicSpec& spec);

  /// Converts and writes with the wall clock as source timestamp. Any thread, no
  /// lock of ours (dds_write is thread-safe). A reliable write blocks up to
  /// DdsConfig::reliable_write_timeout_s when readers lag; false (and counted in
  /// status().failed) when Cyclone refuses the sample.
  bool write(const void* message) override;
  [[nodiscard]] PublisherStatus status() const override;
  /// dds_wait_for_acks: true when every matched reliable reader acknowledged every
  /// sample written so far within `timeout` (immediately true when nothing is
  /// outstanding). Any thread; blocks the caller only.
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) override;

 private:
  std::shared_ptr<Participant> participant_;  // outlives writer_
  const TypeSupport& type_;
  Entity writer_;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> failed_{0};
};

}  // namespace cooperrisk::bus::cyclone
