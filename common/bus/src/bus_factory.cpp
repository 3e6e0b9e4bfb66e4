#include "cooperrisk/bus/bus_factory.hpp"

#include "cooperrisk/bus/cyclone_bus.hpp"
#include "cooperrisk/bus/fastdds_bus.hpp"
#include "cooperrisk/bus/inproc_bus.hpp"

namespace cooperrisk::bus {

std::optional<BusKind> parse_bus_kind(std::string_view name) {
  if (name == "inproc") return BusKind::kInProcess;
  if (name == "fastdds") return BusKind::kFastDds;
  if (name == "cyclone") return BusKind::kCyclone;
  return std::nullopt;
}

std::string_view to_string(BusKind kind) {
  switch (kind) {
    case BusKind::kInProcess: return "inproc";
    case BusKind::kFastDds: return "fastdds";
    case BusKind::kCyclone: return "cyclone";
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
