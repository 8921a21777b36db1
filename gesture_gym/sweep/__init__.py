"""Sweeps (#14): a grid of `gesture-gym train` runs x seeds on Ray (long-lived worker actors), and their results."""
