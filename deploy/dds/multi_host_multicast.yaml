# DDS profile: processes on SEVERAL hosts of one LAN where multicast works (a lab
# switch, a vehicle's Ethernet, a roadside cabinet network). Discovery by SPDP
# multicast; no host list to maintain.
#
# network_interface: empty lets the vendor choose (Fast DDS: every interface; Cyclone:
# the best multicast-capable one). Set it to the LAN interface ("eth0") or its address
# on hosts with several interfaces, or Cyclone may pick the wrong one.
# shared_memory: Fast DDS uses it only between processes of the same host; keep it on
# for bare-metal hosts, turn it off inside containers (container.yaml).
domain_id: 17
network_interface: ""
multicast: true
peers: []
socket_buffer_bytes: 4194304
shared_memory: true
shared_memory_segment_bytes: 16777216
reliable_write_timeout_s: 1.0
