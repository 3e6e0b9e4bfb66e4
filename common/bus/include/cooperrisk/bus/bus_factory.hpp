#pragma once
// The one place a process chooses its bus: `--bus inproc|fastdds|cyclone`.

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/core/clock.hpp"

namespace cooperrisk::bus {

enum class BusKind : std::uint8_t { kInProcess, kFastDds, kCyclone };

/// "inproc", "fastdds" or "cyclone"; nullopt for anything else.
[[nodiscard]] std::optional<BusKind> parse_bus_kind(std::string_view name);
[[nodiscard]] std::string_view to_string(BusKind kind);

/// Creates a bus. `clock` is used by the in-process bus only (DDS buses stamp with
/// wall time) and must outlive the bus. Throws std::runtime_error when a DDS
/// participant cannot be created.
[[nodiscard]] std::unique_ptr<Bus> make_bus(BusKind kind, const DdsConfig& config,
                                            const std::string& node_name, const Clock& clock);

}  // namespace cooperrisk::bus
