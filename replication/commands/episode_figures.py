"""``episode-figure`` and ``attention-figure``: figures of one evaluation episode of a trained run."""

from __future__ import annotations

import argparse

from replication import config, variants
from replication.commands import add_config_argument


def _common(p: argparse.ArgumentParser) -> None:
    add_config_argument(p)
    p.add_argument("--run", required=True, metavar="DIR", help="run directory holding model.pt")
    p.add_argument("--out-png", required=True, metavar="FILE", help="PNG to write")
    p.add_argument("--out-svg", metavar="FILE", help="SVG to write (optional)")
    p.add_argument("--out-source", metavar="CSV", help="write the figure's source data there and draw from that file")
    p.add_argument(
        "--episode",
        type=int,
        default=0,
        metavar="K",
        help="which held-out env seed to roll: index into train.eval_env_seeds (default 0, the first)",
    )


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "episode-figure",
        help="Fig. 1: the world of one evaluation episode with the policy's trajectories",
        description="Fig. 1: the world of one evaluation episode (y down) with the trained policy's UAV paths.",
    )
    _common(p)
    p.add_argument("--variant", choices=variants.NAMES, help="expected variant of the model")
    p.set_defaults(func=run_episode_figure)
    p = subparsers.add_parser(
        "attention-figure",
        help="attention weights of each UAV over the others along one evaluation episode, per head",
        description="Attention weights (critic twin 0) of each UAV over the others along one evaluation episode, "
        "per head, with near-collision, target and collision markers. Needs an attention-variant run.",
    )
    _common(p)
    p.set_defaults(func=run_attention_figure)


def _run(make, args: argparse.Namespace, **kwargs) -> int:
    cfg = config.load(args.config, command=args.command)
    info = make(cfg, args.run, args.out_png, args.out_svg, episode=args.episode, out_source=args.out_source, **kwargs)
    outputs = ", ".join(str(p) for p in (args.out_png, args.out_svg) if p)
    print(f"{outputs}: env seed {info['env_seed']}, {info['outcome']} after {info['steps']} steps")
    return 0


def run_episode_figure(args: argparse.Namespace) -> int:
    from replication.episodes import figures

    return _run(figures.episode_figure, args, variant=args.variant)


def run_attention_figure(args: argparse.Namespace) -> int:
    from replication.episodes import figures

    return _run(figures.attention_figure, args)
