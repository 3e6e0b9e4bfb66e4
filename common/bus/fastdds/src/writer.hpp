#pragma once
// The DataWriter behind a Publisher<T>.

#include <memory>

#include "cooperrisk/bus/bus.hpp"
#include "participant_context.hpp"

namespace cooperrisk::bus::fastdds {

/// A writer of `spec.type` on `spec.topic`. write() converts the plain struct and
/// writes it with the wall-clock source stamp; any thread. Throws
/// std::runtime_error when Fast DDS refuses the DataWriter (e.g. inconsistent QoS).
[[nodiscard]] std::unique_ptr<detail::ErasedWriter> make_fastdds_writer(
    std::shared_ptr<ParticipantContext> context, const detail::TopicSpec& spec);

}  // namespace cooperrisk::bus::fastdds
