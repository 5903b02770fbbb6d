"""``table``: Table 1, per variant the end-of-training metrics as mean and 95% CI over seeds (markdown + CSV)."""

from __future__ import annotations

import argparse

from replication import config
from replication.commands import add_config_argument


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("table", help="write the results table (markdown + CSV)", description=__doc__)
    add_config_argument(p)
    p.add_argument("--episodes", required=True, metavar="PATH", help="episodes.parquet written by aggregate")
    p.add_argument("--eval", required=True, metavar="PATH", help="eval.parquet written by aggregate")
    p.add_argument("--reference", metavar="CSV", help="reference.csv (with --runs: adds the held-out block)")
    p.add_argument("--runs", nargs="+", metavar="DIR", help="run directories holding final_eval.csv")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="table")
    from replication import departures
    from replication.analysis import aggregate, table
    from replication.outputs import write_text

    episodes, evals = aggregate.load_episodes(args.episodes), aggregate.load_eval(args.eval)
    results = table.compute(episodes, evals, cfg["stats"], cfg["variants"])
    markdown = table.to_markdown(results, cfg["stats"], cfg["train"]["eval_episodes"])
    heldout_rows = None
    if args.reference and args.runs:
        from replication.analysis import heldout

        finals, references = aggregate.load_final_evals(args.runs), aggregate.load_reference(args.reference)
        markdown += "\n" + heldout.markdown_block(finals, references, cfg["stats"], cfg["variants"])
        heldout_rows = heldout.table_rows(finals, cfg["stats"], cfg["variants"])
    write_text(args.out_md, departures.with_note(markdown, cfg["departures"]))
    write_text(args.out_csv, table.to_csv(results, heldout_rows))
    print(f"table -> {args.out_md}, {args.out_csv}")
    return 0
