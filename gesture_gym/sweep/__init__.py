"""Sweeps (#14): a grid of `gesture-gym train` runs x seeds on Ray worker actors, and their results."""
