#pragma once
// The DataReader behind a Subscription<T>.

#include <memory>

#include "cooperrisk/bus/bus.hpp"
#include "participant_context.hpp"

namespace cooperrisk::bus::fastdds {

/// A reader of `spec.type` on `spec.topic`. Fast DDS's receive threads only mark it
/// ready in the context's ReadySet; the spinning thread takes, converts and hands
/// samples to `callback`. Payloads that do not deserialize are counted as rejected
/// and reported through `bus` (report_problem). Throws std::runtime_error when Fast
/// DDS refuses the DataReader.
[[nodiscard]] std::unique_ptr<detail::ErasedReader> make_fastdds_reader(
    std::shared_ptr<ParticipantContext> context, const detail::TopicSpec& spec,
    detail::ErasedCallback callback, Bus& bus);

}  // namespace cooperrisk::bus::fastdds
