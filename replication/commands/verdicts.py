"""``verdicts``: the claims' verdicts in several regimes side by side (verdicts.md, verdicts.csv).

Each ``--regime NAME:FOLDER`` names a figures folder holding claims.csv and table1_results.csv.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from replication.errors import ConfigError, RunFileError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("verdicts", help="put the claims' verdicts of several regimes side by side")
    p.add_argument("--regime", required=True, nargs="+", metavar="NAME:FOLDER")
    p.add_argument("--reference", required=True, metavar="CSV", help="reference.csv of the held-out set")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import pandas as pd

    from replication.analysis import aggregate, verdicts
    from replication.outputs import write_text

    regimes = {}
    for token in args.regime:
        name, sep, folder = token.partition(":")
        if not sep or not name:
            raise ConfigError(f"--regime: got {token!r}, expected NAME:FOLDER")
        files = [Path(folder) / "claims.csv", Path(folder) / "table1_results.csv"]
        missing = [str(f) for f in files if not f.is_file()]
        if missing:
            raise RunFileError(f"regime {name}: missing {', '.join(missing)}")
        regimes[name] = tuple(pd.read_csv(f) for f in files)
    long = verdicts.matrix(regimes, aggregate.load_reference(args.reference))
    write_text(args.out_md, verdicts.to_markdown(long))
    write_text(args.out_csv, verdicts.to_csv(long))
    print(f"{long['claim'].nunique()} rows x {len(regimes)} regimes -> {args.out_md}")
    return 0
