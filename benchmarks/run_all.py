"""Runs every benchmark script of this folder (``make bench``) and indexes their results.

Each ``bench_<name>.py`` has ``main(argv)`` accepting ``--out DIR`` (and ``--quick``, ``--full``)
and writes ``<name>.json`` and ``<name>.md`` to that folder. This runner calls them in turn, in
one process, and writes ``README.md`` in the output folder linking the tables.
"""

import argparse
import importlib.util
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
#: C++ micro-benchmarks that write their own tables (argv[1] = output folder); bench_robot and
#: bench_world are run by bench_foundation.py instead.
CPP_BENCHMARKS = ["bench_chomp", "bench_demonstrations"]


def _scripts(only):
    names = sorted(f[len("bench_"):-3] for f in os.listdir(HERE)
                   if f.startswith("bench_") and f.endswith(".py"))
    return [n for n in names if not only or n in only]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--only", nargs="*", help="run only these benchmarks (names after bench_)")
    parser.add_argument("--quick", action="store_true", help="smallest sizes (smoke run)")
    parser.add_argument("--full", action="store_true", help="thesis-size runs (hours)")
    parser.add_argument("--build-dir", default=os.path.join(os.path.dirname(HERE), "build"),
                        help="CMake build folder holding the C++ benchmark executables")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    extra = ["--quick"] if args.quick else (["--full"] if args.full else [])
    failures = []
    timings = []
    for name in CPP_BENCHMARKS:
        if args.only and name[len("bench_"):] + "_cpp" not in args.only:
            continue
        print(f"== {name} (C++)", flush=True)
        start = time.perf_counter()
        exe = os.path.join(args.build_dir, name)
        if not os.path.exists(exe) or subprocess.run([exe, args.out]).returncode != 0:
            failures.append(name)
        timings.append((name[len("bench_"):] + "_cpp", time.perf_counter() - start))
    for name in _scripts(args.only):
        spec = importlib.util.spec_from_file_location(f"bench_{name}", os.path.join(HERE, f"bench_{name}.py"))
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        print(f"== bench_{name}", flush=True)
        start = time.perf_counter()
        try:
            module.main(["--out", args.out] + extra)
        except Exception as error:  # keep going: one broken benchmark must not hide the others
            failures.append(name)
            print(f"bench_{name} failed: {error!r}", file=sys.stderr)
        timings.append((name, time.perf_counter() - start))
    with open(os.path.join(args.out, "README.md"), "w") as f:
        f.write("# Benchmark results\n\nWritten by `make bench` (`benchmarks/run_all.py`).\n\n")
        f.write("| benchmark | table | run time (s) |\n|---|---|---|\n")
        for name, seconds in timings:
            f.write(f"| {name} | [{name}.md]({name}.md) | {seconds:.1f} |\n")
    if failures:
        print("failed benchmarks: " + ", ".join(failures), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
