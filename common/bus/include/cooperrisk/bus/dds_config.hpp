#pragma once
// DDS settings of one process, shared by the Fast DDS and Cyclone DDS buses. Each
// adapter maps them onto its vendor's configuration (Fast DDS transport
// descriptors, Cyclone XML); the mapping and the reasons for the defaults are in
// docs/decisions/0003-dds-settings.md.

#include <cstdint>
#include <string>
#include <vector>

namespace cooperrisk::bus {

/// DDS Security of one participant: the standard plugins of both vendors
/// (authentication PKI-DH, access control, AES-GCM-GMAC cryptography) with the
/// files deploy/security/make_pki.sh writes. All empty = security off; when one is
/// set, all six must be. See docs/security.md.
struct DdsSecurityConfig {
  std::string identity_ca;           ///< PEM certificate of the identity CA
  std::string identity_certificate;  ///< PEM certificate of this participant
  std::string private_key;           ///< PEM private key of this participant
  std::string permissions_ca;        ///< PEM certificate of the permissions CA
  std::string governance;            ///< governance document signed by the permissions CA (S/MIME)
  std::string permissions;           ///< this identity's permissions, signed (S/MIME)

  [[nodiscard]] bool enabled() const {
    return !identity_ca.empty() || !identity_certificate.empty() || !private_key.empty() ||
           !permissions_ca.empty() || !governance.empty() || !permissions.empty();
  }

  template <class V>
  void visit_config(V& v) {
    v("identity_ca", identity_ca, "identity CA certificate (PEM file); all six empty = security off");
    v("identity_certificate", identity_certificate, "this participant's certificate (PEM file)");
    v("private_key", private_key, "this participant's private key (PEM file)");
    v("permissions_ca", permissions_ca, "permissions CA certificate (PEM file)");
    v("governance", governance, "signed governance document (S/MIME file)");
    v("permissions", permissions, "this identity's signed permissions (S/MIME file)");
  }
};

/// Throws std::runtime_error when security is partly configured or a file cannot
/// be read, naming the key ("dds.security.private_key") and the path. Returns the
/// files as absolute paths (the vendors resolve relative ones against their own
/// working directory). Called by both DDS buses before creating a participant.
/// (Relative paths in a `--dds` file are taken relative to that file.)
[[nodiscard]] DdsSecurityConfig checked_security_files(const DdsSecurityConfig& security);

struct DdsConfig {
  /// DDS domain id; processes talk only within one domain.
  std::uint32_t domain_id = 0;
  /// Network interface name ("lo", "eth0") or IPv4 address to use; "" lets the
  /// vendor choose (all interfaces for Fast DDS, the best one for Cyclone).
  std::string network_interface;
  /// Multicast discovery and data. Off for networks and containers that block it;
  /// then `peers` must list the hosts to discover.
  bool multicast = true;
  /// Unicast discovery peers (IPv4 addresses or host names).
  std::vector<std::string> peers;
  /// Socket send and receive buffer sizes. >= 4 MiB so 1 MB risk maps at 10 Hz do
  /// not overflow the kernel buffers (measured: with defaults a best-effort 1 MB
  /// stream Cyclone -> Fast DDS lost 22 of 30 samples).
  std::uint32_t socket_buffer_bytes = 4U * 1024U * 1024U;
  /// Fast DDS shared-memory transport between processes of one host. Turn it off in
  /// containers that do not share the IPC namespace (Fast DDS would pick SHM and
  /// deliver nothing). The Cyclone build of Debian has no shared memory; ignored.
  bool shared_memory = true;
  /// Fast DDS shared-memory segment size. The default 512 KiB makes 1 MB samples
  /// ~12x slower (measured: 12 ms vs 1 ms median).
  std::uint32_t shared_memory_segment_bytes = 16U * 1024U * 1024U;
  /// How long a reliable write may block when the writer's history is full.
  double reliable_write_timeout_s = 1.0;
  /// Participant name shown by DDS tools; defaults to the node name when empty.
  std::string participant_name;
  /// DDS Security; off unless its files are set.
  DdsSecurityConfig security;

  template <class V>
  void visit_config(V& v) {
    v("domain_id", domain_id, "DDS domain id (0-232)");
    v("network_interface", network_interface, "interface name or IPv4 address; empty = vendor default");
    v("multicast", multicast, "multicast discovery and data");
    v("peers", peers, "unicast discovery peers (IPv4 addresses or host names)");
    v("socket_buffer_bytes", socket_buffer_bytes, "socket send/receive buffer size");
    v("shared_memory", shared_memory, "Fast DDS shared-memory transport on one host");
    v("shared_memory_segment_bytes", shared_memory_segment_bytes, "Fast DDS SHM segment size");
    v("reliable_write_timeout_s", reliable_write_timeout_s, "max blocking time of a reliable write");
    v("participant_name", participant_name, "DDS participant name; empty = node name");
    v("security", security, "DDS Security (authentication, access control, encryption)");
  }
};

/// Settings for processes on one host that must keep their traffic on loopback
/// (tests, the demo, benchmarks): 127.0.0.1 only, no multicast, this host as peer.
[[nodiscard]] inline DdsConfig loopback_dds_config(std::uint32_t domain_id) {
  DdsConfig c;
  c.domain_id = domain_id;
  c.network_interface = "127.0.0.1";
  c.multicast = false;
  c.peers = {"127.0.0.1"};
  return c;
}

/// The defaults on `domain_id`, or loopback_dds_config() when `loopback` (what the
/// --domain / --loopback command-line flags select).
[[nodiscard]] inline DdsConfig dds_config_for(std::uint32_t domain_id, bool loopback) {
  if (loopback) return loopback_dds_config(domain_id);
  DdsConfig c;
  c.domain_id = domain_id;
  return c;
}

}  // namespace cooperrisk::bus
