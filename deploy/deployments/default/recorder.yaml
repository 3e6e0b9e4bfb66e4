# Default deployment (docs/deployment.md): the recorder. Every topic into one SQLite
# recording on the recordings volume, until SIGTERM (`docker compose down`/`stop`),
# which closes it cleanly (run_metadata closed_cleanly = 1). An existing recording is
# never replaced: move it away (or set overwrite: true) before the next run.
output: /var/lib/cooperrisk/recordings/default.db
overwrite: false
scenario: crossroad_signal
node_name: recorder
