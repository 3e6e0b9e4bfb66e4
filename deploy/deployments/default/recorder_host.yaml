# Default deployment (docs/deployment.md): the recorder as `cooperrisk launch` runs it on
# one host (deploy/deployments/default.yaml, mixed_vendor.yaml): every topic into
# /tmp/cooperrisk-default.db, replaced by the next run (recorder.yaml is the container's,
# which writes to the recordings volume and never replaces a recording).
output: /tmp/cooperrisk-default.db
overwrite: true
scenario: crossroad_signal
node_name: recorder
