agent_id: cav2
scenario: ../../scenarios/crossroad_signal.yaml
detector: pcl
link: {latency_fixed_s: 0.1, position_noise_m: 0.2, heading_noise_deg: 0.2}
