"""``soft-return``: trained policies (and the demonstrated behaviour) under SAC's own objective, with their
critics' fit (replication.episodes.soft_return); a table per policy and outcome, as CSV and Markdown.

Each ``--policy NAME:RUN_CONFIG:MODEL`` names a run's config (runs/<hash>/config.yaml) and its model.pt; with
``--demonstrated RUN_CONFIG`` the scripted controller is flown as that config's demonstrations are.
"""

from __future__ import annotations

import argparse

from replication.commands import fields

DEFAULT_EPISODES = 100


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "soft-return", help="policies under SAC's objective and their critics' fit", description=__doc__
    )
    p.add_argument("--policy", action="append", default=[], metavar="NAME:RUN_CONFIG:MODEL")
    p.add_argument("--demonstrated", metavar="RUN_CONFIG", help="add the scripted controller flown as its demos are")
    p.add_argument(
        "--episodes", type=int, default=DEFAULT_EPISODES, help=f"held-out layouts (default {DEFAULT_EPISODES})"
    )
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication import config
    from replication.errors import ConfigError

    if args.episodes < 1:
        raise ConfigError(f"--episodes: got {args.episodes}, expected at least 1")
    named = [fields(token, 3, "--policy") for token in args.policy]
    if not named and args.demonstrated is None:
        raise ConfigError("soft-return: got no --policy and no --demonstrated, expected at least one")
    configs = {name: config.load([run_config], command="train") for name, run_config, _ in named}
    demonstrated = config.load([args.demonstrated], command="train") if args.demonstrated else None

    import torch

    from replication.analysis.formats import csv_text, format_number
    from replication.episodes import soft_return
    from replication.episodes.evaluation import held_out_seeds
    from replication.learn.model import load_model
    from replication.outputs import write_text

    torch.set_num_threads(1)  # bits depend on the thread count (as in training); small forward passes gain nothing
    policies = {name: (load_model(model), configs[name]) for name, _, model in named}
    any_cfg = next(iter(configs.values()), demonstrated)
    seeds = held_out_seeds(any_cfg["train"]["eval_episodes"])[: args.episodes]
    table = soft_return.measure(policies, seeds, demonstrated)
    write_text(args.out_csv, csv_text(table))
    header = (
        "| policy | outcome | episodes | steps | reward part | entropy part | soft return | Q | realised | Q bias "
        "| Q vs realised, corr. | critic's pull toward scripted, cos |"
    )
    lines = [
        "# Under SAC's objective: soft return from the start, and the critic's Q against what followed",
        "",
        f"Stochastic policies on {len(seeds)} held-out layouts in their training env; means over agents and "
        "episodes (replication/episodes/soft_return.py says what each column is).",
        "",
        header,
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in table.itertuples():
        cells = (
            r.steps,
            r.reward_part,
            r.entropy_part,
            r.soft_return,
            r.q_predicted,
            r.q_realised,
            r.q_bias,
            r.q_corr,
            r.grad_to_scripted,
        )
        lines.append(f"| {r.policy} | {r.outcome} | {r.episodes} | " + " | ".join(map(format_number, cells)) + " |")
    write_text(args.out_md, "\n".join(lines) + "\n")
    print(f"soft return of {len(policies)} policies on {len(seeds)} layouts -> {args.out_csv}, {args.out_md}")
    return 0
