"""robustarm's benchmark suite (see run.py)."""
