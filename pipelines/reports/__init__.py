"""pipelines.reports: what a person reads and looks at (text, figures, the HTML page)."""
