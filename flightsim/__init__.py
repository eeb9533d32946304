"""flightsim (to come)."""
