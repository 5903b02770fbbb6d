"""``verdicts``: the claims' verdicts in several regimes side by side (verdicts.md, verdicts.csv) and as a forest
plot (verdicts.png, verdicts.svg).

Each ``--regime NAME:FOLDER[:CONFIGURATION]`` names a figures folder holding claims.csv, table1_results.csv and
reference.csv, and optionally the configuration whose rows of ``--peer`` (peer.csv) join its held-out row. A
folder with a departures.csv departs from the paper: its column reads ``NAME (departs: N)``. Each
``--replicate NAME:FOLDER`` is a claims.csv of regime NAME reproduced elsewhere: every verdict says whether it held.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from replication.contracts import PEER_LEARNERS
from replication.errors import ConfigError, RunFileError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("verdicts", help="put the claims' verdicts of several regimes side by side")
    p.add_argument("--regime", required=True, nargs="+", metavar="NAME:FOLDER[:CONFIGURATION]")
    p.add_argument(
        "--replicate",
        action="append",
        default=[],
        metavar="NAME:FOLDER",
        help="a folder holding claims.csv of regime NAME reproduced elsewhere (repeatable): its verdicts held or moved",
    )
    p.add_argument("--peer", metavar="CSV", help="peer.csv: the peer learners' held-out success per configuration")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.add_argument("--out-png", metavar="PATH", help="the forest plot of the verdicts (with --out-svg)")
    p.add_argument("--out-svg", metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import pandas as pd

    from replication import departures
    from replication.analysis import aggregate, forest, peers, verdicts
    from replication.outputs import save_figure, write_text

    regimes = {}
    for token in args.regime:
        name, folder, configuration = (token.split(":") + [""])[:3]
        if not name or not folder or token.count(":") > 2:
            raise ConfigError(f"--regime: got {token!r}, expected NAME:FOLDER[:CONFIGURATION]")
        files = [Path(folder) / f for f in ("claims.csv", "table1_results.csv", "reference.csv")]
        missing = [str(f) for f in files if not f.is_file()]
        if missing:
            raise RunFileError(f"regime {name}: missing {', '.join(missing)}")
        claims, table = (pd.read_csv(f) for f in files[:2])
        peer_rows = pd.DataFrame(columns=peers.COLUMNS)
        if args.peer is not None and configuration:
            peer_rows = peers.peer_rows(args.peer, configuration, PEER_LEARNERS)
        departed = Path(folder) / f"{departures.FILE_STEM}.csv"  # a regime that departs says so in its label
        label = departures.column_label(name, len(pd.read_csv(departed)) if departed.is_file() else 0)
        regimes[label] = (claims, table, aggregate.load_reference(files[2]), peer_rows)
    labels = {token.split(":")[0]: label for token, label in zip(args.regime, regimes, strict=True)}
    replicates: dict[str, list] = {}
    for token in args.replicate:
        name, _, folder = token.partition(":")
        if name not in labels or not folder:
            raise ConfigError(f"--replicate: got {token!r}, expected NAME:FOLDER with NAME one of {sorted(labels)}")
        claims_file = Path(folder) / "claims.csv"
        if not claims_file.is_file():
            raise RunFileError(f"replicate of regime {name}: missing {claims_file}")
        replicates.setdefault(labels[name], []).append(pd.read_csv(claims_file))
    long = verdicts.with_replicates(verdicts.matrix(regimes), replicates)
    write_text(args.out_md, verdicts.to_markdown(long))
    write_text(args.out_csv, verdicts.to_csv(long))
    if args.out_png or args.out_svg:  # verdicts.csv is the forest plot's source data: drawn from the file
        save_figure(forest.render(verdicts.read(args.out_csv)), args.out_png, args.out_svg)
    print(f"{long['claim'].nunique()} rows x {len(regimes)} regimes -> {args.out_md}")
    return 0
