"""`gesture-gym doctor`: the pre-flight measurements (probes.py) and what they mean for a class (verdict.py)."""
