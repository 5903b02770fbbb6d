"""``team-size``: the team-size study's summary (summary.csv, summary.md), the attention effect per N
(effect_vs_n.csv) and held-out success against N (success_vs_n.png, .svg).

Each ``--team N:RUN_CONFIG:REFERENCE`` names a team size, its runs' config (runs/<hash>/config.yaml) and its
reference.csv; each ``--run N:DIR`` one of its run directories (final_eval.csv, provenance.json).
"""

from __future__ import annotations

import argparse

from replication.commands import add_config_argument, fields, runs_by_name
from replication.errors import ConfigError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("team-size", help="summarise the team-size study", description=__doc__)
    add_config_argument(p)
    p.add_argument("--team", required=True, nargs="+", metavar="N:RUN_CONFIG:REFERENCE")
    p.add_argument("--run", required=True, nargs="+", metavar="N:DIR")
    for name in ("csv", "md", "effects", "png", "svg"):
        p.add_argument(f"--out-{name}", required=True, metavar="PATH")
    p.add_argument("--out-source", metavar="CSV", help="write the chart's source data there and draw from that file")
    p.set_defaults(func=run)


def _team_size(name: str, token: str, flag: str) -> int:
    if not name.isdigit():
        raise ConfigError(f"{flag}: got {token!r}, expected a team size (a number of UAVs) before the first ':'")
    return int(name)


def run(args: argparse.Namespace) -> int:
    from replication import config, departures
    from replication.analysis import aggregate, team_size
    from replication.checks.compute import with_train_gflop
    from replication.outputs import save_figure, write_text
    from replication.spec import load_spec

    cfg = config.load(args.config, command="team-size")
    runs = {_team_size(name, name, "--run"): dirs for name, dirs in runs_by_name(args.run).items()}
    teams, references = {}, {}
    for token in args.team:
        name, run_config, reference = fields(token, 3, "--team")
        n = _team_size(name, token, "--team")
        if n in teams:
            raise ConfigError(f"--team {token}: team size {n} is given twice (one scenario per team size)")
        if n not in runs:
            raise ConfigError(f"--team {token}: no --run {n}:DIR names a run of this team")
        run_cfg = config.load([run_config], command="train")
        if run_cfg["env"]["n_uavs"] != n:
            raise ConfigError(f"--team {token}: its runs' config has env.n_uavs = {run_cfg['env']['n_uavs']}, not {n}")
        provenance = with_train_gflop(aggregate.read_provenance(runs[n]), run_cfg)
        teams[n] = team_size.per_seed(aggregate.load_final_evals(runs[n]), provenance)
        references[n] = aggregate.load_reference(reference)
    table = team_size.summary(teams, cfg["stats"])
    effect = team_size.effects(teams, cfg["stats"])
    grown = team_size.growth(teams, cfg["stats"])
    spec = load_spec()
    paper = spec["env.n_uavs"]
    judged = departures.judged_note(["env.n_uavs"], spec)
    departing = [n for n in sorted(teams) if n != paper["value"]]
    note = (
        f"**Teams of {', '.join(map(str, departing))} UAVs depart from the paper** (`env.n_uavs`, paper "
        f"{paper['section']}: {paper['value']}; each team's departures.md). {judged}"
        if departing
        else f"The paper's team of {paper['value']} UAVs only."
    )
    write_text(args.out_csv, team_size.to_csv(table))
    write_text(args.out_effects, team_size.to_csv(effect))
    write_text(args.out_md, team_size.to_markdown(table, effect, grown, references, note))
    from replication import source_data

    chart = source_data.through(team_size.source_data(table, references), args.out_source, team_size.SOURCE_COLUMNS)
    save_figure(team_size.draw(chart), args.out_png, args.out_svg)
    print(f"team sizes {sorted(teams)}: advantage grows with N: {grown['verdict']} -> {args.out_md}")
    return 0
