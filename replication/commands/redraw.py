"""``redraw``: every figure under the given folders re-rendered from the source data committed beside it, with
no runs present (replication.redraw); ``--check`` renders them aside and names each figure whose bytes differ.

Figures whose folder has no source data yet (committed before it existed) are listed and left as they are.
"""

from __future__ import annotations

import argparse
from pathlib import Path

DEFAULT_ROOT = "figures"


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("redraw", help="re-render committed figures from their source data", description=__doc__)
    p.add_argument("folders", nargs="*", default=[DEFAULT_ROOT], metavar="FOLDER", help="default: figures")
    p.add_argument(
        "--check", action="store_true", help="do not write: name every figure whose bytes differ (exit 1 if any)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication import redraw
    from replication.errors import RunFileError

    surveys = []
    for folder in args.folders:
        if not Path(folder).is_dir():
            raise RunFileError(f"{folder}: no such figures folder")
        found = redraw.survey(folder)
        if folder != DEFAULT_ROOT and not found.drawable:
            raise RunFileError(f"{folder}: a figures folder without source data (no figure of it can be redrawn)")
        surveys.append(found)
    drawable = [png for s in surveys for png in s.drawable]
    without = [png for s in surveys for png in s.without_source]
    survey = redraw.Survey(drawable, without)
    if without:
        print(f"{len(without)} figure(s) have no source data yet (their folders predate it), left as they are")
    if not args.check:
        redraw.redraw(survey)
        print(f"redrew {len(drawable)} figure(s) from their source data")
        return 0
    differ = redraw.check(survey)
    for path in differ:
        print(f"differs from what its source data draws: {path}")
    print(f"checked {len(drawable)} figure(s): {len(differ)} differ")
    return 1 if differ else 0
