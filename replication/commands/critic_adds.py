"""``critic-adds``: what the critic teaches, each scenario's held-out success minus its critic-free control's
(critic_adds.csv, .md and the chart drawn from the CSV).

Each ``--run NAME:DIR`` is one run directory (its final_eval.csv) of a scenario or of a control; each
``--control CONTROL=SCENARIO`` pairs a control (``sac.critic_free_actor: true``) with the scenario it controls.
"""

from __future__ import annotations

import argparse

from replication.commands import add_config_argument, runs_by_name
from replication.errors import ConfigError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "critic-adds", help="what the critic adds over its critic-free control", description=__doc__
    )
    add_config_argument(p)
    p.add_argument("--run", required=True, nargs="+", metavar="NAME:DIR")
    p.add_argument("--control", required=True, action="append", metavar="CONTROL=SCENARIO", help="repeat for each")
    for ext in ("csv", "md", "png", "svg"):
        p.add_argument(f"--out-{ext}", required=True, metavar="PATH")
    p.set_defaults(func=run)


def _controls(tokens: list[str], names: set[str]) -> dict[str, str]:
    """{control: scenario} from ``CONTROL=SCENARIO`` tokens, each name one given with --run."""
    controls = {}
    for token in tokens:
        control, sep, scenario = token.partition("=")
        if not sep or not control or not scenario:
            raise ConfigError(f"--control: got {token!r}, expected CONTROL=SCENARIO")
        controls[control] = scenario
    unknown = sorted({n for pair in controls.items() for n in pair} - names)
    if unknown:
        raise ConfigError(f"--control: got scenario(s) {', '.join(unknown)}, expected names given with --run")
    return controls


def run(args: argparse.Namespace) -> int:
    from replication import config

    cfg = config.load(args.config, command="critic-adds")
    runs = runs_by_name(args.run)
    controls = _controls(args.control, set(runs))
    import pandas as pd

    from replication.analysis import aggregate, critic_adds, screening
    from replication.outputs import save_figure, write_text

    seeds = pd.concat(
        [screening.seed_success(name, aggregate.load_final_evals(dirs)) for name, dirs in runs.items()],
        ignore_index=True,
    )
    adds = critic_adds.rows(seeds, controls, cfg["stats"])
    write_text(args.out_csv, critic_adds.to_csv(adds))
    write_text(args.out_md, critic_adds.to_markdown(adds))
    save_figure(critic_adds.render(critic_adds.read(args.out_csv)), args.out_png, args.out_svg)
    print(f"critic adds of {len(controls)} control(s) -> {args.out_csv}, {args.out_md}")
    return 0
