"""Expressions transcribed from the literature, exactly as printed, for checking the
derivations against. Nothing here builds a kernel."""
