"""``straight-overlap``: per run, the held-out layouts its final policy flies against those `straight` flies
(straight_overlap.csv and .md; replication.analysis.straight_overlap says why).

Each ``--scenario NAME:RUN_CONFIG`` names a scenario and its run config (runs/<hash>/config.yaml), whose judged env
straight is flown in; each ``--run NAME:DIR`` is one of its run directories (its final_eval.csv).
"""

from __future__ import annotations

import argparse
import json

from replication.commands import fields, runs_by_name


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "straight-overlap", help="where each policy flies against the straight reference", description=__doc__
    )
    p.add_argument("--scenario", required=True, nargs="+", metavar="NAME:RUN_CONFIG")
    p.add_argument("--run", required=True, nargs="+", metavar="NAME:DIR")
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication import config
    from replication.errors import ConfigError

    scenarios = dict(fields(token, 2, "--scenario") for token in args.scenario)
    runs = runs_by_name(args.run)
    unknown = sorted(set(runs) - set(scenarios))
    if unknown:
        raise ConfigError(f"--run: got scenario(s) {', '.join(unknown)}, expected names given with --scenario")
    configs = {name: config.load([path], command="train") for name, path in scenarios.items()}
    import pandas as pd

    from replication.analysis import aggregate, straight_overlap
    from replication.episodes.evaluation import evaluate, held_out_seeds, reference_controllers
    from replication.outputs import write_text
    from replication.spec import judged
    from replication.world.env import MultiUAVEnv

    finals, flown, by_world = [], [], {}
    for name, dirs in runs.items():
        cfg = configs[name]
        finals.append(aggregate.load_final_evals(dirs).assign(scenario=name))
        # Straight is deterministic: scenarios judged in the same world and on the same layouts share its episodes.
        world = json.dumps([judged(cfg["env"]), cfg["train"]["eval_episodes"]], sort_keys=True, default=str)
        if world not in by_world:
            env = MultiUAVEnv(config=judged(cfg["env"]))
            straight = reference_controllers(cfg)["straight"]
            by_world[world] = evaluate(straight, env, held_out_seeds(cfg["train"]["eval_episodes"]))
        flown.append(by_world[world].assign(scenario=name))
    table = straight_overlap.rows(pd.concat(finals, ignore_index=True), pd.concat(flown, ignore_index=True))
    write_text(args.out_csv, straight_overlap.to_csv(table))
    write_text(args.out_md, straight_overlap.to_markdown(table))
    print(f"{len(table)} runs of {len(runs)} scenarios -> {args.out_md}")
    return 0
