# DDS profile: one process per CONTAINER (deploy/docker/compose.yaml), on a
# user-defined bridge network. UDP only.
#
# shared_memory: false is required. Fast DDS prefers SHM between participants it
# believes share a host; containers without a shared IPC namespace (the default, and
# every container on the host network) then deliver nothing (REFERENCE.md §8).
# Multicast: a Docker/Podman user-defined bridge forwards multicast between its
# containers, so SPDP multicast discovery works there. Overlay networks (Swarm,
# Kubernetes CNIs) usually drop multicast: use multi_host_unicast.yaml with
# shared_memory: false and the containers' fixed addresses as peers.
# network_interface: empty = the vendor's choice (the container's eth0 for Cyclone).
domain_id: 17
network_interface: ""
multicast: true
peers: []
socket_buffer_bytes: 4194304
shared_memory: false
shared_memory_segment_bytes: 16777216
reliable_write_timeout_s: 1.0
