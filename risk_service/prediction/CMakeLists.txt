# Predictors (cooperrisk_prediction): filled in by its first code.
