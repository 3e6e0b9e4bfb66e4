#include "echo.hpp"

#include <atomic>
#include <csignal>
#include <memory>
#include <vector>

#include "cooperrisk/core/clock.hpp"
#include "subprocess.hpp"

namespace cooperrisk::tools {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

template <class T>
struct Leg {
  bus::Publisher<T> pong;
  bus::Subscription<T> ping;
};

}  // namespace

EchoLegs::EchoLegs(bus::Bus& bus, const std::string& topic_prefix, bus::Delivery delivery) {
  msg::for_each_message_type([&]<class T>() {
    auto leg = std::make_shared<Leg<T>>();
    leg->pong = bus.advertise<T>(pong_topic<T>(topic_prefix), echo_qos());
    auto* pong = &leg->pong;
    leg->ping = bus.subscribe<T>(
        ping_topic<T>(topic_prefix), echo_qos(),
        [pong](const T& m, const bus::SampleInfo&) { pong->publish(m); }, delivery);
    legs_.push_back(std::move(leg));
  });
}

EchoLegs::~EchoLegs() = default;

int run_echo(bus::BusKind kind, const bus::DdsConfig& dds, const std::string& topic_prefix,
             bus::Delivery delivery) {
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);
  SystemClock clock;
  auto b = bus::make_bus(kind, dds, "echo", clock);
  const EchoLegs legs(*b, topic_prefix, delivery);
  while (!g_stop) b->spin_once(std::chrono::milliseconds(50));
  return 0;
}

std::vector<std::string> echo_command(bus::BusKind kind, std::uint32_t domain_id,
                                      const std::string& topic_prefix, bus::Delivery delivery,
                                      const std::string& dds_config_path) {
  std::vector<std::string> argv = {self_executable(), "echo",
                                   "--bus", std::string(bus::to_string(kind)),
                                   "--domain", std::to_string(domain_id),
                                   "--topic-prefix", topic_prefix};
  if (delivery == bus::Delivery::kReceiveThread) argv.emplace_back("--receive-thread");
  if (!dds_config_path.empty()) {
    argv.emplace_back("--dds-config");
    argv.push_back(dds_config_path);
  }
  return argv;
}

}  // namespace cooperrisk::tools
