"""The lesson report: one self-contained HTML page of the day's session (`gesture-gym report`)."""
