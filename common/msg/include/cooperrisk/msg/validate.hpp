#pragma once
// Validation of received messages. Every bus runs it on every received sample
// before a callback sees it; a sample that fails is dropped and counted.

#include <cstdint>
#include <optional>
#include <string>

#include "cooperrisk/msg/messages.hpp"

namespace cooperrisk::msg {

/// Upper bounds on sizes a well-formed message never reaches. They stop a
/// malformed or hostile sample from making a node allocate or loop without bound.
struct ValidationLimits {
  std::uint64_t max_sequence_length = 1U << 20;  ///< elements of any list but cells
  std::uint64_t max_string_length = 1024;
  std::uint64_t max_risk_cells = 1U << 24;       ///< steps * rows * cols (16.7 M)
};

/// Checks a message: every floating-point field finite, lengths within `limits`,
/// and the type's own rules (scores in [0, 1], non-negative sizes and sigmas,
/// |rho| < 1, non-empty keys, risk-map geometry consistent with its cells...).
/// Returns nullopt when valid, else one message naming the field, e.g.
/// "RiskMap.cells_f32[1207]: NaN where a finite number is expected".
template <Message T>
[[nodiscard]] std::optional<std::string> validate(const T& message,
                                                  const ValidationLimits& limits = {});

}  // namespace cooperrisk::msg
