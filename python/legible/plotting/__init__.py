"""Plotting helpers (matplotlib); each function takes an optional axes."""
