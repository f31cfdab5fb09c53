"""Data shipped with bikegen: measured bicycles (see bicycles/SOURCE.md)."""
