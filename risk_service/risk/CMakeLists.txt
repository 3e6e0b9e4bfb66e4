# Risk field and maps (cooperrisk_risk): filled in by its first code.
