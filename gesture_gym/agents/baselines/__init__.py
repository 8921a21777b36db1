"""Baseline controllers the trained agents are compared with."""
