# Tracker library (cooperrisk_tracking): filled in by its first code.
