"""The live front end: a pure session, scenes over it, a presenter, and one driver loop."""
