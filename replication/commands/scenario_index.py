"""``scenario-index``: write paper/scenarios/README.md, the index of every scenario (its base, what it changes,
its held-out success in the committed study summaries)."""

from __future__ import annotations

import argparse


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("scenario-index", help="write the index of paper/scenarios/", description=__doc__)
    p.add_argument("--root", default=".", help="the repository; default: here")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from replication.analysis import scenario_index
    from replication.outputs import write_text

    out = Path(args.root) / scenario_index.INDEX
    write_text(out, scenario_index.to_markdown(args.root))
    print(f"-> {out}")
    return 0
