"""``doctor``: this machine's CPU features, the numeric profile in effect, the libraries against constraints.txt,
and whether it is expected to give the committed bytes (exit 0 either way: a report, not a check)."""

from __future__ import annotations

import argparse


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("doctor", help="will this machine give the committed bytes?", description=__doc__)
    p.add_argument("--root", default=".", help="the repository (constraints.txt, tests/fingerprint/); default: here")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication.checks import doctor

    text, _ = doctor.report(args.root)
    print(text, end="")
    return 0
