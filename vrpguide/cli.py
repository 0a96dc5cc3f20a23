"""The ``vrpguide`` command line: ``verify``, ``simulate``, ``bench``."""

import argparse
import json
import sys


def _verify(args):
    from vrpguide import verify

    results = verify.run()
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    else:
        print(verify.format_table(results))
    return 1 if any(r.failed for r in results) else 0


def build_parser():
    parser = argparse.ArgumentParser(
        prog="vrpguide",
        description="VRP kinematic guidance for underactuated AUVs: verify, simulate, benchmark.",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    verify = commands.add_parser(
        "verify", help="check the paper's identities on the product's expressions (exact and randomized)"
    )
    verify.add_argument("--json", action="store_true", help="print a JSON list of results")
    verify.set_defaults(run=_verify)
    return parser


def main(argv=None):
    """Entry point of the ``vrpguide`` command; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except ValueError as error:
        print(f"vrpguide {args.command}: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
