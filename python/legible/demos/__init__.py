"""The steps of ``legible demo`` (``make demo``): each module has ``run(out_dir) -> dict``.

The main job plans functional, predictable and legible motion on the built-in scenes and
writes figures and numbers; the earlier steps show the foundation and CHOMP on their own.
"""

import importlib
import json
import os
import time

#: Demo steps in the order they run; each is a module of this package.
STEPS = ["foundation", "chomp", "legibility", "functional", "teleop", "pointing", "learning"]


def run_all(out_dir="out", steps=None):
    """Runs the demo steps, writes ``out_dir/summary.json`` and returns the per-step numbers."""
    os.makedirs(out_dir, exist_ok=True)
    summary = {}
    for name in steps or STEPS:
        module = importlib.import_module(f"{__name__}.{name}")
        print(f"== {name}", flush=True)
        start = time.perf_counter()
        numbers = module.run(out_dir) or {}
        numbers["demo_time_s"] = round(time.perf_counter() - start, 3)
        summary[name] = numbers
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2, default=float)
    print(f"figures and numbers written to {os.path.abspath(out_dir)}/")
    return summary
