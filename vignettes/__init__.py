"""Executable tutorials (jupytext percent scripts); see ``vignettes/README.md``."""
