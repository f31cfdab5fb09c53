"""Data shipped with bikegen: measured bicycles and riders (see bicycles/SOURCE.md and
riders/SOURCE.md)."""
