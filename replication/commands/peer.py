"""``peer`` and ``imitation``: the two runs that ask whether our learner is the limit on this task.

``peer`` trains stable-baselines3's SAC (centralised) for the env steps our baseline runs of the same
configuration made, and evaluates it on the held-out set. ``imitation`` fits our actor's network to the
``scripted`` controller's actions with the samples and gradient steps of those runs. Both take the budget from
``--budget-runs`` (the runs' provenance.json, mean over runs) or from explicit numbers.
"""

from __future__ import annotations

import argparse

from replication import config
from replication.commands import add_config_argument
from replication.contracts import PEER_LEARNERS


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("peer", help="train and evaluate a peer learner (SB3 SAC)", description=__doc__)
    add_config_argument(p)
    p.add_argument("--learner", required=True, choices=PEER_LEARNERS)
    _common(p)
    budget = p.add_mutually_exclusive_group(required=True)
    budget.add_argument("--env-steps", type=int, metavar="N", help="training env steps")
    budget.add_argument("--budget-runs", nargs="+", metavar="DIR", help="runs whose mean env steps to use")
    p.set_defaults(func=run_peer)
    p = subparsers.add_parser("imitation", help="fit the actor to the scripted controller", description=__doc__)
    add_config_argument(p)
    _common(p)
    p.add_argument("--samples", type=int, metavar="N", help="env steps of demonstrations (with --gradient-steps)")
    p.add_argument("--gradient-steps", type=int, metavar="N", help="Adam steps on batches of sac.batch_size")
    p.add_argument("--budget-runs", nargs="+", metavar="DIR", help="runs whose mean env steps and updates to use")
    p.set_defaults(func=run_imitation)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--seed", required=True, type=int)
    p.add_argument("--out", required=True, metavar="DIR", help="run directory for final_eval.csv, provenance.json")


def _budget(run_dirs: list[str]) -> tuple[int, int]:
    """(env steps, update rounds) of the given runs, mean over runs, rounded."""
    from replication.analysis import aggregate

    provenance = aggregate.read_provenance(run_dirs)
    return round(float(provenance["env_steps"].mean())), round(float(provenance["update_rounds"].mean()))


def run_peer(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="peer")
    from replication.peers import sb3_sac

    sb3_sac.sb3_arguments(cfg, args.learner)  # a config SB3 cannot express fails before the budget is read
    steps = args.env_steps if args.env_steps is not None else _budget(args.budget_runs)[0]
    provenance = sb3_sac.run(cfg, args.learner, args.seed, steps, args.out)
    print(
        f"{args.learner} seed {args.seed}: {provenance['env_steps']} env steps, {provenance['update_rounds']} "
        f"updates in {provenance['wall_seconds']:.1f} s"
    )
    return 0


def run_imitation(args: argparse.Namespace) -> int:
    from replication.errors import ConfigError

    cfg = config.load(args.config, command="imitation")
    explicit = (args.samples, args.gradient_steps)
    if (args.budget_runs is None) == (None in explicit):
        raise ConfigError("imitation: give either --budget-runs, or both --samples and --gradient-steps")
    samples, steps = explicit if args.budget_runs is None else _budget(args.budget_runs)
    from replication.episodes import imitation

    provenance = imitation.run(cfg, args.seed, samples, steps, args.out)
    print(
        f"imitation seed {args.seed}: {provenance['env_steps']} samples, {steps} gradient steps "
        f"(final loss {provenance['final_loss']:.4f}) in {provenance['wall_seconds']:.1f} s"
    )
    return 0
