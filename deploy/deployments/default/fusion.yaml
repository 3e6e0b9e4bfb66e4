# Default deployment (docs/deployment.md): the roadside fusion server. Late fusion and
# tracking of the four agents' detections, one view per ego CAV.
node_name: fusion
mode: v2x
egos: [cav1, cav2]
