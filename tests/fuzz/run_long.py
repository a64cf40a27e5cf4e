"""Long fuzzing profile (`make fuzz`): >= 10,000 calls over the public entry points, each in
a worker process with a timeout; writes the summary table benchmarks/results/fuzz.md.

Findings are recorded rather than raised: each distinct (entry point, kind, message head) is
listed once with its count and the first input that showed it.
"""

import argparse
import collections
import os
import platform
import re
import sys
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import seed as hseed

sys.path.insert(0, os.path.dirname(__file__))
import fuzzlib  # noqa: E402
from legible.log import progress  # noqa: E402

# Calls per entry point at --scale 1 (planners are slower per call).
CALLS = {name: 900 for name in fuzzlib.ENTRY_POINTS}
CALLS.update({"plan_functional": 400, "chomp": 400, "robot.ik": 400})
CALLS.update({"cli": 400})


def run_entry(worker, entry, n, seed, stats, findings):
    @hseed(seed)
    @settings(max_examples=n, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(fuzzlib.ENTRY_POINTS[entry])
    def body(args):
        kind, detail, seconds = worker.call(entry, args)
        stats[entry][kind] += 1
        stats[entry]["seconds"] += seconds
        if kind in fuzzlib.FAILURES:
            # Numbers (times, sizes) vary within one finding: group by the message's words.
            head = re.sub(r"[-+]?\d[\d.e+-]*", "#", detail.splitlines()[0][:160]) if detail else ""
            key = (entry, kind, head)
            if key not in findings:
                findings[key] = {"count": 0, "args": repr(args)[:400]}
            findings[key]["count"] += 1

    body()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scale", type=float, default=1.0, help="multiplies the calls per entry point")
    ap.add_argument("--seed", type=int, default=17)
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds before a call counts as a hang")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                  "benchmarks", "results", "fuzz.md"))
    args = ap.parse_args()
    stats = collections.defaultdict(collections.Counter)
    findings = {}
    fuzzlib.STRICT_TIME = True  # overruns of 1.1 x limit + 10 ms are findings here
    worker = fuzzlib.Worker(timeout=args.timeout)
    t0 = time.monotonic()
    try:
        for entry in progress(fuzzlib.ENTRY_POINTS, desc="fuzz entry points"):
            n = max(1, int(CALLS[entry] * args.scale))
            t = time.monotonic()
            run_entry(worker, entry, n, args.seed, stats, findings)
            print(f"{entry}: {sum(v for k, v in stats[entry].items() if k != 'seconds')} calls, "
                  f"{time.monotonic() - t:.1f} s", flush=True)
    finally:
        worker.close()
    total_s = time.monotonic() - t0
    kinds = ["ok", "rejected", "untyped", "broken", "crash", "hang"]
    lines = ["# Fuzzing summary (`make fuzz`)", "",
             f"`tests/fuzz/run_long.py --scale {args.scale} --seed {args.seed}`: hypothesis-generated inputs, "
             f"each call in a worker process (timeout {args.timeout:g} s). Wall time {total_s:.0f} s on a "
             f"shared, loaded 2-core machine ({platform.python_version()}). 'rejected' = a typed error "
             "(the project's errors, ValueError, TypeError); every other column but 'ok' is a finding. "
             "Entry points marked * belong to the planning-core rooms (CHOMP, observer): their findings "
             "are listed for that room, not fixed here. For `cli` (legible.cli.main(argv) called in the worker process), 'ok' = "
             "one of the documented exit codes 0-4 with no exception out of main and no traceback on stderr; the "
             "other file entry points load mutated files written by the worker (tests/fuzz/fuzz_files.py).", "",
             "| entry point | calls | " + " | ".join(kinds) + " | seconds |",
             "|---|---:|" + "---:|" * len(kinds) + "---:|"]
    total_calls = 0
    total = collections.Counter()
    for entry in fuzzlib.ENTRY_POINTS:
        s = stats[entry]
        calls = sum(s[k] for k in kinds)
        total_calls += calls
        for k in kinds:
            total[k] += s[k]
        mark = "*" if entry in fuzzlib.CORE_ROOMS else ""
        lines.append(f"| `{entry}`{mark} | {calls} | " + " | ".join(str(s[k]) for k in kinds) +
                     f" | {s['seconds']:.0f} |")
    lines.append(f"| **all** | {total_calls} | " + " | ".join(str(total[k]) for k in kinds) + " | |")
    lines += ["", "## Findings", ""]
    if not findings:
        lines.append("None.")
    for (entry, kind, head), f in sorted(findings.items()):
        mark = " (planning-core room)" if entry in fuzzlib.CORE_ROOMS else ""
        lines.append(f"- **{entry}**{mark}, {kind} x{f['count']}: {head}  ")
        lines.append(f"  first input: `{f['args']}`")
    with open(args.out, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
