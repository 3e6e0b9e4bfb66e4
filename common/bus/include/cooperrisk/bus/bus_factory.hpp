#pragma once
// The one place a process chooses its bus: `--bus inproc|fastdds|cyclone`.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/core/clock.hpp"

namespace cooperrisk::bus {

enum class BusKind : std::uint8_t { kInProcess, kFastDds, kCyclone };

/// Names of the bus kinds in configs and on the command line (config enum names).
constexpr auto enum_names(BusKind) {
  return std::array{std::pair{BusKind::kInProcess, std::string_view("inproc")},
                    std::pair{BusKind::kFastDds, std::string_view("fastdds")},
                    std::pair{BusKind::kCyclone, std::string_view("cyclone")}};
}

/// The bus section of every process's config.
struct BusConfig {
  /// inproc is for tests and single-process runs only.
  BusKind kind = BusKind::kCyclone;
  DdsConfig dds;

  template <class V>
  void visit_config(V& v) {
    v("kind", kind, "bus implementation: inproc, fastdds or cyclone");
    v("dds", dds, "DDS settings (fastdds and cyclone)");
  }
};

/// "inproc", "fastdds" or "cyclone"; nullopt for anything else.
[[nodiscard]] std::optional<BusKind> parse_bus_kind(std::string_view name);
[[nodiscard]] std::string_view to_string(BusKind kind);

/// Creates a bus. `clock` is used by the in-process bus only (DDS buses stamp with
/// wall time) and must outlive the bus. Throws std::runtime_error when a DDS
/// participant cannot be created.
[[nodiscard]] std::unique_ptr<Bus> make_bus(BusKind kind, const DdsConfig& config,
                                            const std::string& node_name, const Clock& clock);

}  // namespace cooperrisk::bus
