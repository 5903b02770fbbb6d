"""``figure``: Fig. 3 (reward), Fig. 4 (steps) or the success-rate curve from the aggregated episodes table."""

from __future__ import annotations

import argparse

from replication import config
from replication.commands import add_config_argument
from replication.contracts import PEER_LEARNERS

KINDS = ("reward", "steps", "success")


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("figure", help="draw a learning-curve figure (PNG + SVG)", description=__doc__)
    add_config_argument(p)
    p.add_argument("--kind", required=True, choices=KINDS, help="reward (Fig. 3), steps (Fig. 4) or success")
    p.add_argument("--episodes", required=True, metavar="PATH", help="episodes.parquet written by aggregate")
    p.add_argument("--reference", metavar="CSV", help="reference.csv: draw the reference controllers' levels")
    p.add_argument("--peer", metavar="CSV", help="peer.csv: draw the peer learners' held-out success (success only)")
    p.add_argument("--configuration", metavar="NAME", help="with --peer: the configuration's rows (literal, ...)")
    p.add_argument("--out-source", metavar="CSV", help="write the figure's source data there and draw from that file")
    p.add_argument("--out-png", required=True, metavar="PATH")
    p.add_argument("--out-svg", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="figure")
    from replication import source_data
    from replication.analysis import aggregate, curves
    from replication.outputs import save_figure

    episodes = aggregate.load_episodes(args.episodes)
    references = aggregate.load_reference(args.reference) if args.reference else None
    peers = None
    if args.peer is not None:
        from replication.analysis import peers as peer_table
        from replication.errors import ConfigError

        if args.kind != "success" or not args.configuration:
            raise ConfigError("--peer: expected --kind success and a --configuration naming the peer table's rows")
        peers = peer_table.peer_rows(args.peer, args.configuration, PEER_LEARNERS)
    source = curves.source_data(episodes, args.kind, cfg["stats"], cfg["variants"], references, peers)
    fig = curves.draw(source_data.through(source, args.out_source, curves.SOURCE_COLUMNS), args.kind)
    save_figure(fig, args.out_png, args.out_svg)
    print(f"{args.kind} figure -> {args.out_png}, {args.out_svg}")
    return 0
