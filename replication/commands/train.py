"""``train``: one seeded training run into a run directory."""

from __future__ import annotations

import argparse

from replication import config, variants
from replication.commands import add_config_argument


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("train", help="train one (variant, seed) run", description=__doc__)
    add_config_argument(p)
    p.add_argument("--variant", required=True, choices=variants.NAMES)
    p.add_argument("--seed", required=True, type=int)
    p.add_argument("--out", required=True, metavar="DIR", help="run directory for episodes.csv, eval.csv, ...")
    p.add_argument(
        "--checkpoint",
        metavar="PATH",
        help="resumable checkpoint; if it exists the run resumes from it, and it is removed when the run ends",
    )
    p.add_argument("--no-progress", action="store_true", help="no tqdm progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication.learn import train  # heavy imports after argument parsing

    cfg = config.load(args.config, command="train")
    provenance = train.run(
        cfg, args.variant, args.seed, args.out, checkpoint=args.checkpoint, progress=not args.no_progress
    )
    print(
        f"{args.variant} seed {args.seed}: {provenance['episodes']} episodes, {provenance['env_steps']} env steps, "
        f"{provenance['update_rounds']} update rounds in {provenance['wall_seconds']:.1f} s"
    )
    return 0
