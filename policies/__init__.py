"""Shipped policies: NAME.pt (a state dict) and NAME.json (its manifest) per env."""
