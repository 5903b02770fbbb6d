"""``record``: a rerun recording (.rrd) of a trained run's evaluation episodes."""

from __future__ import annotations

import argparse

from replication import config, variants
from replication.commands import add_config_argument


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("record", help="record a run's evaluation episodes as a rerun .rrd", description=__doc__)
    add_config_argument(p)
    p.add_argument("--run", required=True, metavar="DIR", help="run directory holding model.pt")
    p.add_argument("--out", required=True, metavar="FILE", help="the .rrd file to write")
    p.add_argument(
        "--episodes",
        type=int,
        metavar="K",
        help="evaluation episodes to record, on the first K held-out env seeds (default: config record.episodes)",
    )
    p.add_argument(
        "--variant",
        choices=variants.NAMES,
        help="expected variant of the model (default: whatever model.pt holds)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication.episodes import recording  # heavy imports after argument parsing

    cfg = config.load(args.config, command="record")
    summary = recording.record(cfg, args.run, args.out, episodes=args.episodes, variant=args.variant)
    outcomes = ", ".join(f"seed {e['env_seed']}: {e['outcome']} ({e['steps']} steps)" for e in summary["episodes"])
    print(f"{args.out}: {summary['variant']} model, {len(summary['episodes'])} episodes ({outcomes})")
    return 0
