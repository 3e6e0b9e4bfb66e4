#pragma once
// The echo process used by `demo` and `bench bus`: for every message type T it
// subscribes to <prefix>/ping/<topic of T> and republishes each sample unchanged on
// <prefix>/pong/<topic of T>. Run as `cooperrisk echo --bus ... --topic-prefix ...`.

#include <memory>
#include <string>
#include <vector>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/bus/dds_config.hpp"

namespace cooperrisk::tools {

/// QoS of the echo legs: reliable, so nothing the demo or the bench sends is lost.
inline bus::QoS echo_qos() { return bus::QoS::reliable(16); }

/// Topic names of the two legs for message type T.
template <msg::Message T>
std::string ping_topic(const std::string& prefix) {
  return prefix + "/ping/" + std::string(msg::MessageTraits<T>::default_topic);
}
template <msg::Message T>
std::string pong_topic(const std::string& prefix) {
  return prefix + "/pong/" + std::string(msg::MessageTraits<T>::default_topic);
}

/// The echo legs of every message type on `bus`; echoing lasts while this lives.
class EchoLegs {
 public:
  EchoLegs(bus::Bus& bus, const std::string& topic_prefix, bus::Delivery delivery);
  ~EchoLegs();
  EchoLegs(const EchoLegs&) = delete;
  EchoLegs& operator=(const EchoLegs&) = delete;

 private:
  std::vector<std::shared_ptr<void>> legs_;
};

/// Echoes every message type until SIGINT/SIGTERM; returns the exit code.
int run_echo(bus::BusKind kind, const bus::DdsConfig& dds, const std::string& topic_prefix,
             bus::Delivery delivery);

/// argv to start the echo process (this executable) for `kind` with `dds_config_path`
/// (empty: loopback settings on `domain_id`).
std::vector<std::string> echo_command(bus::BusKind kind, std::uint32_t domain_id,
                                      const std::string& topic_prefix, bus::Delivery delivery,
                                      const std::string& dds_config_path);

}  // namespace cooperrisk::tools
