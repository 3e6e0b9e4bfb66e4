# Optimal assignment (cooperrisk_assignment): filled in by its first code.
