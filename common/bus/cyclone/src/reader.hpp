#pragma once
// A Subscription's Cyclone data reader.
//
// Delivery::kSpin (default): samples stay in the DDS reader cache, where the history
// QoS (KEEP_LAST n per key) applies, until the spinning thread drains them. The
// data-available listener runs on a Cyclone thread (or inside a local writer's
// dds_write) and only marks the reader ready; it never takes.
// Delivery::kReceiveThread: the listener itself takes and runs the callback, on that
// Cyclone thread (docs/decisions/0004-bus-threading-and-delivery.md).

#include <dds/dds.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/detail/ready_set.hpp"
#include "entity.hpp"
#include "participant.hpp"
#include "type_support.hpp"

namespace cooperrisk::bus::cyclone {

class Reader final : public detail::ErasedReader, public detail::Drainable {
 public:
  /// Creates the data reader of `spec`, with its listener (throws
  /// std::runtime_error on failure). `callback` runs in drain() (kSpin), or on the
  /// Cyclone listener thread (kReceiveThread), where it must not destroy its own
  /// subscription (deleting a reader waits for its running listener).
  Reader(std::shared_ptr<Participant> participant, std::shared_ptr<detail::ReadySet> ready,
         const detail::TopicSpec& spec, detail::ErasedCallback callback);
  /// Deletes the DDS reader (which waits for a running listener), then leaves the
  /// ready set.
  ~Reader() override;

  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  [[nodiscard]] SubscriptionStatus status() const override;
  /// Valid samples in the reader cache (not yet taken). Any thread.
  [[nodiscard]] std::size_t available() const override;
  /// Takes everything available (with loans), converts it and runs the callback for
  /// each valid sample; returns how many. Spinning thread only. Safe when a callback
  /// destroys this reader.
  std::size_t drain() override;

 private:
  /// drain() of at most `limit` samples; the listener's entry for kReceiveThread.
  std::size_t take_and_deliver(dds_entity_t reader, std::size_t limit);
  static void on_data_available(dds_entity_t reader, void* arg);
  static void on_deadline_missed(dds_entity_t reader, dds_requested_deadline_missed_status_t status,
                                 void* arg);

  std::shared_ptr<Participant> participant_;  // outlives reader_
  std::shared_ptr<detail::ReadySet> ready_;
  const TypeSupport& type_;
  // Shared with a running drain(), so a callback may destroy this reader.
  std::shared_ptr<const detail::ErasedCallback> callback_;
  std::shared_ptr<std::atomic<bool>> alive_;
  const bool on_receive_thread_;  // Delivery::kReceiveThread
  // kReceiveThread: a local writer's dds_write and Cyclone's receive thread may both
  // run the listener; one take-and-deliver at a time keeps the callback serial.
  std::mutex deliver_mutex_;
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  // Also set by the listener, which may fire before the constructor has stored it.
  std::atomic<dds_entity_t> handle_{0};
  Entity reader_;  // last: deleted first, before the members the listener uses
};

}  // namespace cooperrisk::bus::cyclone
