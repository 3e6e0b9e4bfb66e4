#include "participant_setup.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <ifaddrs.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <array>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>

namespace cooperrisk::bus::fastdds {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

bool is_ipv4_address(const std::string& text) {
  in_addr addr{};
  return inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

std::string to_text(const in_addr& addr) {
  std::array<char, INET_ADDRSTRLEN> buffer{};
  inet_ntop(AF_INET, &addr, buffer.data(), buffer.size());
  return buffer.data();
}

Locator_t udpv4_locator(const std::string& address, std::uint32_t port) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  locator.port = port;
  return locator;
}

// The builtin plugins of the DDS Security specification, configured by participant
// properties (docs/security.md).
void add_security_properties(const DdsSecurityConfig& security, dds::DomainParticipantQos& qos) {
  const DdsSecurityConfig files = checked_security_files(security);
  auto& properties = qos.properties().properties();
  const auto set = [&](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  // Fast DDS 2.9 reads "file://PATH" only (measured: "file:/abs" is an unsupported URI).
  const auto file = [](const std::string& path) { return "file://" + path; };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file(files.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(files.identity_certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(files.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(files.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", file(files.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

std::string interface_ipv4(const std::string& name_or_address) {
  if (is_ipv4_address(name_or_address)) return name_or_address;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) {
    throw std::runtime_error("Fast DDS bus: cannot list network interfaces (getifaddrs)");
  }
  std::unique_ptr<ifaddrs, decltype(&freeifaddrs)> guard(list, &freeifaddrs);
  for (const ifaddrs* it = list; it != nullptr; it = it->ifa_next) {
    if (it->ifa_addr != nullptr && it->ifa_addr->sa_family == AF_INET &&
        name_or_address == it->ifa_name) {
      return to_text(reinterpret_cast<const sockaddr_in*>(it->ifa_addr)->sin_addr);
    }
  }
  throw std::runtime_error("Fast DDS bus: network_interface '" + name_or_address +
                           "' is neither an IPv4 address nor an interface with one");
}

std::string peer_ipv4(const std::string& host) {
  if (is_ipv4_address(host)) return host;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* result = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &result) != 0 || result == nullptr) {
    throw std::runtime_error("Fast DDS bus: peer '" + host + "' does not resolve to IPv4");
  }
  std::unique_ptr<addrinfo, decltype(&freeaddrinfo)> guard(result, &freeaddrinfo);
  return to_text(reinterpret_cast<const sockaddr_in*>(result->ai_addr)->sin_addr);
}

namespace {

std::mutex& lease_mutex() {
  static std::mutex m;
  return m;
}

std::set<std::int32_t>& leased_ids() {
  static std::set<std::int32_t> ids;
  return ids;
}

}  // namespace

ParticipantIdLease::ParticipantIdLease() {
  std::lock_guard lock(lease_mutex());
  auto& ids = leased_ids();
  id_ = 0;
  while (ids.contains(id_)) ++id_;
  ids.insert(id_);
}

ParticipantIdLease::~ParticipantIdLease() {
  std::lock_guard lock(lease_mutex());
  leased_ids().erase(id_);
}

dds::DomainParticipantQos make_participant_qos(const DdsConfig& config,
                                               const std::string& node_name,
                                               dds::DomainParticipantQos base) {
  if (config.domain_id > kMaxDomainId) {
    throw std::runtime_error("Fast DDS bus: domain_id " + std::to_string(config.domain_id) +
                             " out of range (0-" + std::to_string(kMaxDomainId) + ")");
  }
  base.name(config.participant_name.empty() ? node_name : config.participant_name);

  const std::string interface_address =
      config.network_interface.empty() ? std::string() : interface_ipv4(config.network_interface);

  // Our own transports only. Socket sizes go on the descriptor: the participant-
  // level send/listen sizes reach the builtin transports only (REFERENCE.md §8).
  base.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = config.socket_buffer_bytes;
  udp->receiveBufferSize = config.socket_buffer_bytes;
  if (!interface_address.empty()) udp->interfaceWhiteList.push_back(interface_address);
  if (!config.multicast) udp->maxInitialPeersRange = kUnicastPeerParticipants;
  base.transport().user_transports.push_back(udp);
  if (config.shared_memory) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    // The default 512 KiB segment makes 1 MB samples ~12x slower.
    shm->segment_size(config.shared_memory_segment_bytes);
    base.transport().user_transports.push_back(shm);
  }

  if (config.security.enabled()) add_security_properties(config.security, base);

  auto& builtin = base.wire_protocol().builtin;
  const auto& ports = base.wire_protocol().port;
  for (const auto& peer : config.peers) {
    // Port 0: Fast DDS sends to the discovery port of participant ids
    // 0..maxInitialPeersRange on that host.
    builtin.initialPeersList.push_back(udpv4_locator(peer_ipv4(peer), 0));
  }
  if (config.multicast) {
    // A non-empty peers list replaces Fast DDS's default initial peer (the SPDP
    // multicast group): keep announcing there too.
    if (!builtin.initialPeersList.empty()) {
      builtin.initialPeersList.push_back(
          udpv4_locator("239.255.0.1", ports.getMulticastPort(config.domain_id)));
    }
  } else {
    // An explicit unicast metatraffic locator without a multicast one turns off
    // multicast discovery; port 0 lets Fast DDS pick the well-known port of its
    // participant id, which is what peers probe.
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(
        udpv4_locator(interface_address.empty() ? "0.0.0.0" : interface_address, 0));
    if (builtin.initialPeersList.empty()) {
      // Nobody to discover but this host: processes on one machine still meet.
      builtin.initialPeersList.push_back(
          udpv4_locator(interface_address.empty() ? "127.0.0.1" : interface_address, 0));
    }
  }
  return base;
}

}  // namespace cooperrisk::bus::fastdds
