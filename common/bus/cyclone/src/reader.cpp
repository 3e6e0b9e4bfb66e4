#include "reader.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <array>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cooperrisk/core/clock.hpp"
#include "qos_mapping.hpp"

namespace cooperrisk::bus::cyclone {
namespace {

// Samples taken per dds_take: bounds the converted copies held at once (16 risk
// maps are ~20 MB) while keeping the per-call overhead small for small samples.
constexpr std::int32_t kTakeBatch = 16;
// Samples one drain() delivers before yielding to the other ready readers; the
// rest is delivered by the next spin_once (the reader re-marks itself ready).
constexpr std::size_t kMaxPerDrain = 4096;

}  // namespace

Reader::Reader(std::shared_ptr<Participant> participant, std::shared_ptr<detail::ReadySet> ready,
               const detail::TopicSpec& spec, detail::ErasedCallback callback)
    : participant_(std::move(participant)),
      ready_(std::move(ready)),
      type_(type_support(spec.type)),
      callback_(std::make_shared<const detail::ErasedCallback>(std::move(callback))),
      alive_(std::make_shared<std::atomic<bool>>(true)),
      on_receive_thread_(spec.delivery == Delivery::kReceiveThread) {
  const dds_entity_t topic = participant_->topic(spec.topic, spec.type);
  const QosPtr qos = make_endpoint_qos(spec.qos, participant_->config());
  const ListenerPtr listener(dds_create_listener(this));
  if (!listener) throw std::runtime_error("Cyclone DDS: dds_create_listener failed");
  dds_lset_data_available(listener.get(), &Reader::on_data_available);
  dds_lset_requested_deadline_missed(listener.get(), &Reader::on_deadline_missed);
  // The listener is attached at creation, so nothing that arrives (historical
  // TRANSIENT_LOCAL data included) goes unnoticed. The reader copies the listener.
  const dds_entity_t handle =
      dds_create_reader(participant_->subscriber(spec.qos.partition), topic, qos.get(), listener.get());
  reader_ = Entity(check_entity(
      handle, "dds_create_reader(\"" + spec.topic + "\", " + to_string(spec.qos) + ")"));
  handle_.store(handle, std::memory_order_release);
}

Reader::~Reader() {
  alive_->store(false, std::memory_order_release);
  reader_.reset();       // no listener runs after this returns
  ready_->remove(this);  // so no notify() can re-add it
}

void Reader::on_data_available(dds_entity_t reader, void* arg) {
  auto* self = static_cast<Reader*>(arg);
  self->handle_.store(reader, std::memory_order_release);
  if (self->on_receive_thread_) {
    // Until empty: the listener fires again only when new data arrives.
    std::lock_guard lock(self->deliver_mutex_);
    (void)self->take_and_deliver(reader, std::numeric_limits<std::size_t>::max());
  } else {
    self->ready_->notify(self);
  }
}

void Reader::on_deadline_missed(dds_entity_t /*reader*/,
                                dds_requested_deadline_missed_status_t status, void* arg) {
  auto* self = static_cast<Reader*>(arg);
  self->deadline_missed_.store(status.total_count, std::memory_order_relaxed);
}

SubscriptionStatus Reader::status() const {
  SubscriptionStatus s;
  dds_subscription_matched_status_t matched{};
  if (dds_get_subscription_matched_status(reader_.get(), &matched) == DDS_RETCODE_OK) {
    s.matched = matched.current_count;
  }
  s.received = received_.load(std::memory_order_relaxed);
  s.deadline_missed = deadline_missed_.load(std::memory_order_relaxed);
  // Wire-level rejections happen inside Cyclone's deserializer, invisible here.
  s.rejected = 0;
  return s;
}

std::size_t Reader::available() const {
  // Serialized references, not deserialized copies: counting 1 MB maps stays cheap.
  // dds_readcdr marks them READ, which take() ignores (it takes any state).
  std::vector<ddsi_serdata*> refs(64);
  std::vector<dds_sample_info_t> infos(refs.size());
  for (;;) {
    const dds_return_t n =
        dds_readcdr(reader_.get(), refs.data(), static_cast<std::uint32_t>(refs.size()),
                    infos.data(), DDS_ANY_STATE);
    if (n < 0) return 0;
    std::size_t valid = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) ++valid;
      ddsi_serdata_unref(refs[i]);
    }
    if (static_cast<std::size_t>(n) < refs.size()) return valid;
    refs.resize(refs.size() * 4);  // the cache may hold more: count again, all at once
    infos.resize(refs.size());
  }
}

std::size_t Reader::drain() {
  const dds_entity_t reader = handle_.load(std::memory_order_acquire);
  if (reader <= 0 || on_receive_thread_) return 0;
  return take_and_deliver(reader, kMaxPerDrain);
}

std::size_t Reader::take_and_deliver(dds_entity_t reader, std::size_t limit) {
  // Locals only after a callback: it may have destroyed this reader.
  const auto callback = callback_;
  const auto alive = alive_;
  const TypeSupport& type = type_;
  std::atomic<std::uint64_t>& received = received_;

  struct Taken {
    PlainMessage message;
    SampleInfo info;
  };
  std::vector<Taken> taken;
  taken.reserve(kTakeBatch);
  std::size_t delivered = 0;
  while (delivered < limit) {
    std::array<void*, kTakeBatch> samples{};  // all null: Cyclone lends the samples
    std::array<dds_sample_info_t, kTakeBatch> infos{};
    const dds_return_t n = dds_take(reader, samples.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n <= 0) return delivered;  // no data, or the reader is gone
    const std::int64_t now = SystemClock::wall_now_ns();
    taken.clear();
    for (dds_return_t i = 0; i < n; ++i) {
      // Invalid samples only carry instance state (disposed / no writers).
      if (!infos[i].valid_data) continue;
      taken.push_back({type.from_c(samples[i]), {infos[i].source_timestamp, now}});
    }
    // Back to Cyclone before the callbacks run: they may take long or publish.
    (void)dds_return_loan(reader, samples.data(), n);
    for (auto& t : taken) {
      received.fetch_add(1, std::memory_order_relaxed);
      (*callback)(t.message.get(), t.info);
      ++delivered;
      if (!alive->load(std::memory_order_acquire)) return delivered;
    }
    if (n < kTakeBatch) return delivered;
  }
  ready_->notify(this);  // limit reached (spin delivery): continue in the next spin_once
  return delivered;
}

}  // namespace cooperrisk::bus::cyclone
