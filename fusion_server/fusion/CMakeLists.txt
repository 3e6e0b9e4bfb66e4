# Late fusion library (cooperrisk_fusion): filled in by its first code.
