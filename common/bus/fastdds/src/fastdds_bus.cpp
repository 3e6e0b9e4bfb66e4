#include "cooperrisk/bus/fastdds_bus.hpp"

#include "participant_context.hpp"
#include "reader.hpp"
#include "writer.hpp"

namespace cooperrisk::bus {

namespace {

class FastDdsBus final : public Bus {
 public:
  FastDdsBus(const DdsConfig& config, const std::string& node_name)
      : context_(std::make_shared<fastdds::ParticipantContext>(config, node_name)) {}
  // Entities stay until the last Publisher/Subscription goes; receive-thread
  // deliveries stop here.
  ~FastDdsBus() override { context_->detach_bus(); }

  std::size_t spin_once(std::chrono::nanoseconds timeout) override {
    const std::size_t handled = context_->ready_set().drain_ready(timeout);
    deliver_problems();
    return handled;
  }

  [[nodiscard]] std::string_view kind() const override { return "fastdds"; }

 protected:
  std::unique_ptr<detail::ErasedWriter> make_writer(const detail::TopicSpec& spec) override {
    return fastdds::make_fastdds_writer(context_, spec);
  }

  std::unique_ptr<detail::ErasedReader> make_reader(const detail::TopicSpec& spec,
                                                    detail::ErasedCallback callback) override {
    return fastdds::make_fastdds_reader(context_, spec, std::move(callback), *this);
  }

 private:
  // Writers and readers share it: the participant goes with the last of them.
  std::shared_ptr<fastdds::ParticipantContext> context_;
};

}  // namespace

std::unique_ptr<Bus> make_fastdds_bus(const DdsConfig& config, const std::string& node_name) {
  return std::make_unique<FastDdsBus>(config, node_name);
}

}  // namespace cooperrisk::bus
