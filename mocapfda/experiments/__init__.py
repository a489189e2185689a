"""End-to-end runs of the paper's experiments, their tables and figures (the CLI calls these)."""
