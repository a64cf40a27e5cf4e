"""Command line: ``legible demo`` runs the main job on the built-in scenes; ``legible robots``
lists the built-in robots; ``legible info`` prints versions."""

import argparse
import sys


def _demo(args):
    from . import demos

    demos.run_all(args.out, steps=args.steps or None)
    return 0


def _robots(_args):
    from . import robots

    for name, make in (("PointRobot(2)", lambda: robots.PointRobot(2)),
                       ("PlanarArm([0.5, 0.4, 0.3])", lambda: robots.PlanarArm([0.5, 0.4, 0.3])),
                       ("wam7()", robots.wam7)):
        print(f"{name:28s} {make()!r}")
    return 0


def _info(_args):
    import numpy

    from . import __version__

    print(f"legible {__version__}, numpy {numpy.__version__}, python {sys.version.split()[0]}")
    return 0


def main(argv=None):
    """Entry point of the ``legible`` command."""
    parser = argparse.ArgumentParser(prog="legible", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="run the main job on the built-in scenes, write figures")
    demo.add_argument("--out", default="out", help="output directory (default: out)")
    demo.add_argument("--steps", nargs="*", help="run only these demo steps")
    demo.set_defaults(func=_demo)
    sub.add_parser("robots", help="list the built-in robots").set_defaults(func=_robots)
    sub.add_parser("info", help="print versions").set_defaults(func=_info)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
