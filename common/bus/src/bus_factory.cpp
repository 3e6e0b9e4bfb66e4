#include "cooperrisk/bus/bus_factory.hpp"

#include "cooperrisk/bus/cyclone_bus.hpp"
#include "cooperrisk/bus/fastdds_bus.hpp"
#include "cooperrisk/bus/inproc_bus.hpp"

namespace cooperrisk::bus {

std::optional<BusKind> parse_bus_kind(std::string_view name) {
  for (const auto& [kind, kind_name] : enum_names(BusKind{})) {
    if (kind_name == name) return kind;
  }
  return std::nullopt;
}

std::string_view to_string(BusKind kind) {
  for (const auto& [k, kind_name] : enum_names(BusKind{})) {
    if (k == kind) return kind_name;
  }
  return "?";
}

std::unique_ptr<Bus> make_bus(BusKind kind, const DdsConfig& config, const std::string& node_name,
                              const Clock& clock) {
  switch (kind) {
    case BusKind::kInProcess: return std::make_unique<InProcessBus>(clock);
    case BusKind::kFastDds: return make_fastdds_bus(config, node_name);
    case BusKind::kCyclone: return make_cyclone_bus(config, node_name);
  }
  return nullptr;
}

}  // namespace cooperrisk::bus
