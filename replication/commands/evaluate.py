"""``reference`` and ``final-eval``: policies on the held-out set (the seeds of eval.csv and 200 more).

``reference`` evaluates the reference controllers (random, straight, scripted) into ``reference.csv``, with the
imitation reference's row (its run's final_eval.csv) when given;
``final-eval`` evaluates a trained run's final deterministic policy into its ``final_eval.csv``.
"""

from __future__ import annotations

import argparse

from replication import config
from replication.commands import add_config_argument
from replication.variants import NAMES


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "reference", help="evaluate the reference controllers on the held-out set", description=__doc__
    )
    add_config_argument(p)
    p.add_argument(
        "--imitation", metavar="CSV", help="final_eval.csv of the imitation reference: one more row, 'imitation'"
    )
    p.add_argument("--out", required=True, metavar="CSV", help="reference.csv to write")
    p.set_defaults(func=run_reference)
    p = subparsers.add_parser(
        "final-eval", help="evaluate a trained run's final policy on the held-out set", description=__doc__
    )
    add_config_argument(p)
    p.add_argument("--run", required=True, metavar="DIR", help="run directory holding model.pt")
    p.add_argument("--variant", required=True, choices=NAMES, help="the run's variant (checked against model.pt)")
    p.add_argument("--seed", required=True, type=int, help="the run's training seed (labels the rows)")
    p.add_argument("--out", required=True, metavar="CSV", help="final_eval.csv to write")
    p.set_defaults(func=run_final_eval)


def run_reference(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="reference")
    from replication.episodes import evaluation
    from replication.outputs import write_text

    table = evaluation.reference_table(cfg)
    if args.imitation is not None:
        from replication.analysis import aggregate
        from replication.contracts import FINAL_EVAL_COLUMNS

        rows = aggregate.read_table(args.imitation, FINAL_EVAL_COLUMNS, "imitation final evaluation")
        table = evaluation.with_imitation(table, rows)
    write_text(args.out, table.to_csv(index=False))
    for row in table.itertuples():
        print(f"{row.policy}: success {row.success_rate:.3f}, collision {row.collision_rate:.3f} ({row.episodes} ep.)")
    return 0


def run_final_eval(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="final-eval")
    from replication.episodes import evaluation, traces
    from replication.outputs import write_text

    run = traces.load_run(cfg, args.run, args.variant)
    rows = evaluation.final_eval(evaluation.trained_policy(run.agent), cfg, args.variant, args.seed)
    write_text(args.out, rows.to_csv(index=False))
    print(f"{args.out}: success {(rows['outcome'] == 'success').mean():.3f} over {len(rows)} held-out episodes")
    return 0
