"""Subcommands of `gesture-gym`, one module each."""
