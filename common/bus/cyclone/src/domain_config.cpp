#include "domain_config.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <string_view>

namespace cooperrisk::bus::cyclone {
namespace {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

bool is_ipv4_address(const std::string& text) {
  in_addr addr{};
  return inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

std::string bytes(std::uint64_t n) { return std::to_string(n) + "B"; }

// One builtin plugin: the library Debian installs beside libddsc (found by CMake:
// COOPERRISK_CYCLONE_SECURITY_DIR), else the bare name on the library path.
std::string plugin_library(std::string_view name, std::string_view init, std::string_view finalize) {
  const std::string dir = COOPERRISK_CYCLONE_SECURITY_DIR;
  const std::string path = dir.empty() ? std::string(name) : dir + "/lib" + std::string(name) + ".so";
  return "<Library path=\"" + xml_escape(path) + "\" initFunction=\"" + std::string(init) +
         "\" finalizeFunction=\"" + std::string(finalize) + "\"/>";
}

std::string file_uri(const std::string& path) { return "file:" + xml_escape(path); }

// The DDS Security section (docs/security.md); files checked and made absolute.
std::string security_xml(const DdsSecurityConfig& security) {
  const DdsSecurityConfig files = checked_security_files(security);
  std::string xml = "<Security><Authentication>";
  xml += plugin_library("dds_security_auth", "init_authentication", "finalize_authentication");
  xml += "<IdentityCertificate>" + file_uri(files.identity_certificate) + "</IdentityCertificate>";
  xml += "<IdentityCA>" + file_uri(files.identity_ca) + "</IdentityCA>";
  xml += "<PrivateKey>" + file_uri(files.private_key) + "</PrivateKey>";
  xml += "</Authentication><AccessControl>";
  xml += plugin_library("dds_security_ac", "init_access_control", "finalize_access_control");
  xml += "<Governance>" + file_uri(files.governance) + "</Governance>";
  xml += "<PermissionsCA>" + file_uri(files.permissions_ca) + "</PermissionsCA>";
  xml += "<Permissions>" + file_uri(files.permissions) + "</Permissions>";
  xml += "</AccessControl><Cryptographic>";
  xml += plugin_library("dds_security_crypto", "init_crypto", "finalize_crypto");
  xml += "</Cryptographic></Security>";
  return xml;
}

}  // namespace

std::string make_domain_xml(const DdsConfig& config, const DomainTuning& tuning) {
  // Unicast discovery (no multicast, or explicit peers) sends to fixed, guessable
  // ports, which needs a participant index per process (REFERENCE.md §8); with
  // multicast only, Cyclone's default ephemeral ports are fine.
  const bool unicast_discovery = !config.multicast || !config.peers.empty();

  std::string xml = "<CycloneDDS><Domain id=\"any\"><General>";
  if (!config.network_interface.empty()) {
    const char* attribute = is_ipv4_address(config.network_interface) ? "address" : "name";
    xml += "<Interfaces><NetworkInterface ";
    xml += attribute;
    xml += "=\"" + xml_escape(config.network_interface) + "\"/></Interfaces>";
  }
  xml += "<AllowMulticast>";
  xml += config.multicast ? "true" : "false";
  xml += "</AllowMulticast>";
  xml += "<MaxMessageSize>" + bytes(tuning.max_message_bytes) + "</MaxMessageSize>";
  xml += "<FragmentSize>" + bytes(tuning.fragment_bytes) + "</FragmentSize>";
  xml += "</General><Discovery>";
  if (unicast_discovery) {
    xml += "<ParticipantIndex>auto</ParticipantIndex>";
    xml += "<MaxAutoParticipantIndex>" + std::to_string(tuning.max_auto_participant_index) +
           "</MaxAutoParticipantIndex>";
    xml += "<Peers>";
    for (const auto& peer : config.peers) xml += "<Peer address=\"" + xml_escape(peer) + "\"/>";
    // Without multicast Cyclone does not even find participants of its own host
    // (measured); the loopback peer makes one-host deployments work unconfigured.
    const bool listed =
        std::find(config.peers.begin(), config.peers.end(), "127.0.0.1") != config.peers.end();
    if (!config.multicast && !listed) xml += "<Peer address=\"127.0.0.1\"/>";
    xml += "</Peers>";
  }
  xml += "</Discovery><Internal>";
  // `max`, not `min`: request the size and take what the kernel grants (capped by
  // net.core.rmem_max / wmem_max, 208 KiB on a stock kernel). With `min` every Cyclone
  // bus failed to start on a stock kernel (measured); reliable topics still deliver
  // with small buffers, through retransmissions. Raise the sysctls for 1 MB at 10 Hz.
  xml += "<SocketReceiveBufferSize max=\"" + bytes(config.socket_buffer_bytes) + "\"/>";
  xml += "<SocketSendBufferSize max=\"" + bytes(config.socket_buffer_bytes) + "\"/>";
  xml += "<Watermarks><WhcHigh>" + bytes(tuning.whc_high_bytes) + "</WhcHigh></Watermarks>";
  // Key hashes in outgoing DATA, discovery included: without them Fast DDS 2.9 never
  // notices that a Cyclone reader was deleted (measured: its writer's matched count
  // stays 1 until the whole participant goes).
  xml += "<GenerateKeyhash>true</GenerateKeyhash>";
  xml += "</Internal>";
  if (config.security.enabled()) xml += security_xml(config.security);
  xml += "</Domain></CycloneDDS>";
  return xml;
}

}  // namespace cooperrisk::bus::cyclone
