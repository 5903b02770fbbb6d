"""``bench``: env step, action and SAC-update times against the matmul FLOP floor (a benchmark, not a test);
``--walls`` adds what a contributor waits for, each timed end to end in a fresh process (issue 45)."""

from __future__ import annotations

import argparse
import json


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("bench", help="benchmark env step, action and update cost", description=__doc__)
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a report")
    p.add_argument(
        "--repeats", type=int, default=30, help="timed calls per round; each result is the best of 5 round medians"
    )
    p.add_argument(
        "--walls",
        action="store_true",
        help="also time what a contributor waits for: `redraw --check --all figures` (every committed figure drawn: "
        "about a minute and a half on 2 cores) and the README's test command (minutes; a checkout only)",
    )
    p.set_defaults(func=run)


def walls() -> dict[str, tuple[float, str]]:
    """What a contributor waits for, by name: (wall seconds, what was done), each run fresh (see ``--walls``)."""
    from replication.checks.redraw_wall import redraw_wall
    from replication.checks.suite_wall import suite_wall

    return {"redraw": redraw_wall(), "tests": suite_wall()}


def run(args: argparse.Namespace) -> int:
    from replication.checks import bench

    result = bench.measure(repeats=args.repeats)
    timed = walls() if args.walls else {}
    if args.json and timed:
        walls_s = {name: seconds for name, (seconds, _) in timed.items()}
        print(json.dumps({**json.loads(bench.as_json(result)), "walls_s": walls_s}))
    elif args.json:
        print(bench.as_json(result))
    else:
        lines = [f"{name + ' wall':<18} {s:8.1f} s   ({done})" for name, (s, done) in timed.items()]
        print("\n".join([bench.report(result), *lines]))
    return 0
