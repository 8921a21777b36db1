"""Landmark geometry, filters, and the gesture mapper: plain arrays in, actions out."""
