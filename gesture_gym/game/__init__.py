"""Matches: modes, rounds, scoring, the Arena. Pure logic: no pygame."""
