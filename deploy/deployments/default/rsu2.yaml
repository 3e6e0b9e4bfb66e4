# Default deployment (docs/deployment.md): the agent process of roadside unit rsu2 of
# deploy/scenarios/crossroad_signal.yaml. PCL detector on the simulated LiDAR, a 100 ms
# V2X link with the paper's mildest pose noise. Paths are relative to this file.
agent_id: rsu2
scenario: ../../scenarios/crossroad_signal.yaml
detector: pcl
link: {latency_fixed_s: 0.1, position_noise_m: 0.2, heading_noise_deg: 0.2}
