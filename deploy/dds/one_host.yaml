# DDS profile: every process of the deployment on ONE host (the demo machine, a test
# rig, a laptop). Loaded with `--dds deploy/dds/one_host.yaml` by every role executable
# (keys: `cooperrisk config defaults dds`; mapping: docs/decisions/0003-dds-settings.md).
#
# Traffic stays on loopback: nothing leaves the host, no multicast is needed (many
# laptops and CI runners have none on lo). Fast DDS processes additionally talk over
# shared memory (16 MiB segments: 1 MB risk maps ~1 ms instead of ~12 ms with the
# 512 KiB default); Fast DDS <-> Cyclone goes over UDP on 127.0.0.1 (Debian's
# Cyclone has no shared memory). Cyclone gets `ParticipantIndex auto` and the
# 127.0.0.1 peer from the adapter because multicast is off.
domain_id: 17
network_interface: lo
multicast: false
peers: [127.0.0.1]
socket_buffer_bytes: 4194304
shared_memory: true
shared_memory_segment_bytes: 16777216
reliable_write_timeout_s: 1.0
