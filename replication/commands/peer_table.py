"""``peer-table``: our critics and the peer learners side by side on the held-out set (peer.csv, peer.md).

Each ``--run CONFIGURATION:DIR`` names a run directory (final_eval.csv, provenance.json) and the configuration it
belongs to (literal, competent, ...); the learner is read from the run's provenance.
"""

from __future__ import annotations

import argparse

from replication import config
from replication.commands import add_config_argument
from replication.errors import ConfigError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("peer-table", help="tabulate our runs beside the peer runs", description=__doc__)
    add_config_argument(p)
    p.add_argument("--run", required=True, nargs="+", metavar="CONFIGURATION:DIR")
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="peer-table")
    runs = []
    for token in args.run:
        configuration, sep, folder = token.partition(":")
        if not sep or not configuration or not folder:
            raise ConfigError(f"--run: got {token!r}, expected CONFIGURATION:DIR")
        runs.append((configuration, folder))
    from replication.analysis import peers
    from replication.outputs import write_text

    frame = peers.table(runs, cfg["stats"])
    write_text(args.out_csv, peers.to_csv(frame))
    write_text(args.out_md, peers.to_markdown(frame))
    for r in frame.itertuples():
        print(f"{r.configuration} {r.learner}: held-out success {r.heldout_success:.3f} ({r.n_seeds} seeds)")
    return 0
