"""``diagnostics-figure``: the learning diagnostics of every run (Q, log-probability, walls, |action|)."""

from __future__ import annotations

import argparse

from replication import config
from replication.commands import add_config_argument


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("diagnostics-figure", help="draw the learning diagnostics figure", description=__doc__)
    add_config_argument(p)
    p.add_argument("--runs", required=True, nargs="+", metavar="DIR", help="run directories with diagnostics.csv")
    p.add_argument("--out-source", metavar="CSV", help="write the figure's source data there and draw from that file")
    p.add_argument("--out-png", required=True, metavar="PATH")
    p.add_argument("--out-svg", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="diagnostics-figure")
    from replication import source_data
    from replication.analysis import diagnostics
    from replication.outputs import save_figure

    source = diagnostics.source_data(diagnostics.load(args.runs), cfg["stats"], cfg["variants"])
    fig = diagnostics.draw(source_data.through(source, args.out_source, diagnostics.SOURCE_COLUMNS))
    save_figure(fig, args.out_png, args.out_svg)
    print(f"diagnostics -> {args.out_png}, {args.out_svg}")
    return 0
