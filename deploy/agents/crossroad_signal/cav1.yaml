# CAV 1 of deploy/scenarios/crossroad_signal.yaml: PCL detector, a 100 ms link with the
# paper's mildest pose noise.
agent_id: cav1
scenario: ../../scenarios/crossroad_signal.yaml
detector: pcl
link: {latency_fixed_s: 0.1, position_noise_m: 0.2, heading_noise_deg: 0.2}
