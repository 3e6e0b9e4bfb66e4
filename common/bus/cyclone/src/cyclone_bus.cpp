// The Cyclone DDS Bus: a participant, a ready set, and writers/readers created on
// demand. Everything vendor-specific is in the other files of this folder.

#include "cooperrisk/bus/cyclone_bus.hpp"

#include <memory>
#include <utility>

#include "cooperrisk/bus/detail/ready_set.hpp"
#include "domain_config.hpp"
#include "participant.hpp"
#include "reader.hpp"
#include "writer.hpp"

namespace cooperrisk::bus {
namespace {

class CycloneBus final : public Bus {
 public:
  CycloneBus(const DdsConfig& config, const std::string& node_name)
      : participant_(std::make_shared<cyclone::Participant>(config, node_name)),
        ready_(std::make_shared<detail::ReadySet>()) {}

  // Writers and readers still held by the application keep the participant (and
  // the ready set) alive; it is deleted with the last of them.
  ~CycloneBus() override = default;

  std::size_t spin_once(std::chrono::nanoseconds timeout) override {
    const std::size_t handled = ready_->drain_ready(timeout);
    deliver_problems();
    return handled;
  }

  [[nodiscard]] std::string_view kind() const override { return "cyclone"; }

 protected:
  std::unique_ptr<detail::ErasedWriter> make_writer(const detail::TopicSpec& spec) override {
    return std::make_unique<cyclone::Writer>(participant_, spec);
  }

  std::unique_ptr<detail::ErasedReader> make_reader(const detail::TopicSpec& spec,
                                                    detail::ErasedCallback callback) override {
    return std::make_unique<cyclone::Reader>(participant_, ready_, spec, std::move(callback));
  }

 private:
  std::shared_ptr<cyclone::Participant> participant_;
  std::shared_ptr<detail::ReadySet> ready_;
};

}  // namespace

std::unique_ptr<Bus> make_cyclone_bus(const DdsConfig& config, const std::string& node_name) {
  return std::make_unique<CycloneBus>(config, node_name);
}

std::string cyclone_config_xml(const DdsConfig& config) { return cyclone::make_domain_xml(config); }

}  // namespace cooperrisk::bus
