"""``summary``: the screening summary of several scenarios (summary.csv, summary.md, the ranked chart).

Each ``--scenario NAME:RUN_CONFIG:EPISODES`` names a scenario, its runs' config file (runs/<hash>/config.yaml)
and its episodes.parquet; each ``--run NAME:DIR`` one of its run directories (final_eval.csv, provenance.json).
"""

from __future__ import annotations

import argparse

from replication import config
from replication.commands import add_config_argument, fields, runs_by_name
from replication.errors import ConfigError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("summary", help="summarise a screening of scenarios", description=__doc__)
    add_config_argument(p)
    p.add_argument("--scenario", required=True, nargs="+", metavar="NAME:RUN_CONFIG:EPISODES")
    p.add_argument("--run", required=True, nargs="+", metavar="NAME:DIR")
    p.add_argument("--reference", required=True, metavar="CSV", help="reference.csv of the held-out set")
    p.add_argument(
        "--departures",
        action="append",
        default=[],
        metavar="NAME=KEY[,KEY...]",
        help="a scenario that departs from the paper and the paper values it changes; repeat for each",
    )
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.add_argument("--out-source", metavar="CSV", help="write the chart's source data there and draw from that file")
    p.add_argument("--out-png", required=True, metavar="PATH")
    p.add_argument("--out-svg", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="summary")
    import pandas as pd

    from replication.analysis import aggregate, screening
    from replication.checks.compute import with_train_gflop
    from replication.outputs import save_figure, write_text

    runs = runs_by_name(args.run)
    references = aggregate.load_reference(args.reference)
    straight = screening.reference_success(references, "straight")
    rows, seeds = [], []
    for token in args.scenario:
        name, run_config, episodes_path = fields(token, 3, "--scenario")
        episodes = aggregate.load_episodes(episodes_path)
        gflop = with_train_gflop(aggregate.read_provenance(runs[name]), config.load([run_config], command="train"))
        finals = aggregate.load_final_evals(runs[name])
        rows += screening.summary_rows(name, episodes, finals, gflop, straight, cfg["stats"]["bin_episodes"])
        seeds.append(screening.seed_success(name, finals))
    departed = {}
    for token in args.departures:
        name, sep, keys = token.partition("=")
        if not sep or not name or not keys:
            raise ConfigError(f"--departures: got {token!r}, expected NAME=KEY[,KEY...]")
        departed[name] = keys.split(",")
    summary = screening.with_departures(pd.DataFrame(rows, columns=screening.COLUMNS), departed)
    write_text(args.out_csv, screening.to_csv(summary))
    write_text(args.out_md, screening.to_markdown(summary, references))
    from replication import source_data

    ranked = screening.source_data(pd.concat(seeds, ignore_index=True), references)
    ranked = source_data.through(ranked, args.out_source, screening.SOURCE_COLUMNS)
    save_figure(screening.draw(ranked), args.out_png, args.out_svg)
    print(f"summary of {len(seeds)} scenarios -> {args.out_csv}, {args.out_md}")
    return 0
