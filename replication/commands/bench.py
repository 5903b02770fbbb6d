"""``bench``: env step, action and SAC-update times against the matmul FLOP floor (a benchmark, not a test)."""

from __future__ import annotations

import argparse


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("bench", help="benchmark env step, action and update cost", description=__doc__)
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a report")
    p.add_argument(
        "--repeats", type=int, default=30, help="timed calls per round; each result is the best of 5 round medians"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication.checks import bench

    result = bench.measure(repeats=args.repeats)
    print(bench.as_json(result) if args.json else bench.report(result))
    return 0
