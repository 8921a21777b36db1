"""Shipped run-time files (hand model, demo clips, sounds, icon): see README.md here."""
