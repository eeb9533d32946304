"""pipelines (to come)."""
