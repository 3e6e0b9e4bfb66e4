# DDS profile: processes on SEVERAL hosts where multicast is blocked or unwanted
# (routed networks, Wi-Fi, cloud VPCs, most cellular V2X back-ends). Discovery by
# unicast to a fixed peer list; multicast off for discovery and data.
#
# `peers` lists EVERY host that runs a process of the deployment (this host included
# or not: 127.0.0.1 is added for same-host discovery). Replace the example addresses
# with your hosts' (IPv4 addresses or names that resolve at start-up).
# Facts (REFERENCE.md §8, verified in all four vendor directions):
#   * Cyclone unicast discovery needs `ParticipantIndex auto` (fixed, guessable ports);
#     the adapter sets it whenever peers are listed or multicast is off, with up to
#     120 participants per host (MaxAutoParticipantIndex 119).
#   * Fast DDS probes participant ids 0..31 on every peer (32 processes per host).
#   * No Fast DDS Discovery Server: its clients are invisible to Cyclone, and
#     deployments mix vendors.
domain_id: 17
network_interface: ""
multicast: false
peers: [10.77.0.11, 10.77.0.12, 10.77.0.13]
socket_buffer_bytes: 4194304
shared_memory: true
shared_memory_segment_bytes: 16777216
reliable_write_timeout_s: 1.0
