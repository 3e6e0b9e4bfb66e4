#pragma once
// One deadline for the acknowledgments of several publishers: what a node waits for
// before its process exits (the nodes' flush()).

#include <algorithm>
#include <chrono>

#include "cooperrisk/bus/bus.hpp"

namespace cooperrisk::bus {

/// Waits until every matched reliable subscription acknowledged everything each of
/// `publishers` wrote, within one `timeout` for all; true when all did. What a node does
/// before its process exits: a writer deleted with samples in flight can take them
/// along (the last tick report of a lock-step node, say).
template <class... Publishers>
bool wait_for_acknowledgments(std::chrono::nanoseconds timeout, Publishers&... publishers) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const auto left = [&] {
    return std::max(std::chrono::nanoseconds(0),
                    std::chrono::duration_cast<std::chrono::nanoseconds>(
                        deadline - std::chrono::steady_clock::now()));
  };
  return (publishers.wait_for_acknowledgments(left()) && ...);
}

}  // namespace cooperrisk::bus
