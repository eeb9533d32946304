"""aerodb (to come)."""
