#include "writer.hpp"

#include <exception>
#include <utility>

#include "cooperrisk/core/clock.hpp"
#include "qos_mapping.hpp"
#include "scratch_arena.hpp"

namespace cooperrisk::bus::cyclone {
namespace {

// One scratch arena per thread rather than per writer: writes need no lock of ours,
// and a write nested in another one (a receive-thread callback that publishes, run
// by Cyclone's local delivery inside the outer dds_write) only extends the arena;
// it is rewound when the outermost write returns. A per-writer lock held across
// dds_write could deadlock two such relays publishing to each other.
struct ThreadScratch {
  ScratchArena arena;
  int depth = 0;
};

ThreadScratch& thread_scratch() {
  thread_local ThreadScratch scratch;
  return scratch;
}

}  // namespace

Writer::Writer(std::shared_ptr<Participant> participant, const detail::TopicSpec& spec)
    : participant_(std::move(participant)), type_(type_support(spec.type)) {
  const dds_entity_t topic = participant_->topic(spec.topic, spec.type);
  const QosPtr qos = make_endpoint_qos(spec.qos, participant_->config());
  writer_ = Entity(
      check_entity(dds_create_writer(participant_->publisher(spec.qos.partition), topic,
                                     qos.get(), nullptr),
                   "dds_create_writer(\"" + spec.topic + "\", " + to_string(spec.qos) + ")"));
}

bool Writer::write(const void* message) {
  ThreadScratch& scratch = thread_scratch();
  dds_return_t rc = DDS_RETCODE_ERROR;
  ++scratch.depth;
  try {
    rc = type_.write(writer_.get(), message, SystemClock::wall_now_ns(), scratch.arena);
  } catch (const std::exception&) {
    rc = DDS_RETCODE_BAD_PARAMETER;  // unrepresentable sample (sequence > 2^32-1)
  }
  if (--scratch.depth == 0) scratch.arena.reset();
  if (rc < 0) {
    failed_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  published_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

bool Writer::wait_for_acknowledgments(std::chrono::nanoseconds timeout) {
  const dds_duration_t limit = timeout.count() > 0 ? timeout.count() : 0;
  return dds_wait_for_acks(writer_.get(), limit) == DDS_RETCODE_OK;
}

PublisherStatus Writer::status() const {
  PublisherStatus s;
  dds_publication_matched_status_t matched{};
  if (dds_get_publication_matched_status(writer_.get(), &matched) == DDS_RETCODE_OK) {
    s.matched = matched.current_count;
  }
  s.published = published_.load(std::memory_order_relaxed);
  s.failed = failed_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace cooperrisk::bus::cyclone
