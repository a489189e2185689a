"""Subcommands on recorded files: ``angles``, ``curves``, ``filter`` (each ``add_arguments``/``run``)."""
