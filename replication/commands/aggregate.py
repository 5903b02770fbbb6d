"""``aggregate``: run directories' episodes.csv and eval.csv validated and joined into two parquet tables."""

from __future__ import annotations

import argparse


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "aggregate", help="join run directories into episodes/eval parquet tables", description=__doc__
    )
    p.add_argument("--runs", required=True, nargs="+", metavar="DIR", help="run directories (one per variant, seed)")
    p.add_argument("--episodes-out", required=True, metavar="PATH", help="parquet file of all training episodes")
    p.add_argument("--eval-out", required=True, metavar="PATH", help="parquet file of all evaluations")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication.analysis import aggregate

    episodes, evals = aggregate.aggregate(args.runs)
    aggregate.write_parquet(args.episodes_out, episodes, aggregate.EPISODES_SCHEMA)
    aggregate.write_parquet(args.eval_out, evals, aggregate.EVAL_SCHEMA)
    runs = episodes[["variant", "seed"]].drop_duplicates()
    print(
        f"{len(runs)} runs ({', '.join(sorted(runs['variant'].unique()))}): {len(episodes)} episode rows -> "
        f"{args.episodes_out}, {len(evals)} eval rows -> {args.eval_out}"
    )
    return 0
