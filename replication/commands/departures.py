"""``departures``: departures.md and departures.csv, the paper values a configuration changes and why."""

from __future__ import annotations

import argparse

from replication.commands import add_config_argument


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "departures", help="write departures.md and departures.csv from a config's departures", description=__doc__
    )
    add_config_argument(p)
    p.add_argument("--spec", metavar="YAML", help="the paper's values (default: paper/spec.yaml here)")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication import config, departures
    from replication.checks import validate_env as validate
    from replication.outputs import write_text
    from replication.spec import load_spec

    cfg = config.load(args.config, command="departures")
    spec = load_spec(args.spec)
    reasons = cfg["departures"]
    judged = validate.judge(spec, cfg, reasons)
    if judged.problems:
        raise config.ConfigError("invalid departures:\n  " + "\n  ".join(judged.problems))
    rows = departures.table(
        [
            {"key": m.key, "section": m.section, "paper": validate.show(m.paper), "config": validate.show(m.actual)}
            | {"reason": reasons[m.key]}
            for m in judged.departed
        ]
    )
    write_text(args.out_md, departures.to_markdown(rows, spec))
    write_text(args.out_csv, departures.to_csv(rows))
    print(f"{len(rows)} departure(s) -> {args.out_md}, {args.out_csv}")
    return 0
