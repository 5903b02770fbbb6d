"""``validate-env``: the env of the config against the paper's values, gymnasium's check_env, random rollouts."""

from __future__ import annotations

import argparse
import json

from replication.commands import add_config_argument


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "validate-env",
        help="check the env and the config against paper/spec.yaml; write env_spec.json",
        description=__doc__
        + " Exits 2, writing nothing, when a paper value differs (one line per key) or check_env fails;"
        " the median env step time is printed, never written.",
    )
    add_config_argument(p)
    p.add_argument("--out", required=True, metavar="JSON", help="where to write the summary, e.g. env_spec.json")
    p.add_argument(
        "--spec", metavar="YAML", help="the paper's values (default: paper/spec.yaml in the current directory)"
    )
    p.add_argument(
        "--allow-resized",
        action="store_true",
        help="report, instead of failing on, differences in sizes and budgets marked resizable in the spec "
        "(episodes, max_steps, batch, network, buffer, warm-up, cadences): for reduced runs such as tests/smoke.yaml",
    )
    p.add_argument(
        "--departure",
        action="append",
        default=[],
        metavar="KEY",
        help="a paper value (key of the spec) this config changes on purpose, as its `departures` list it; "
        "repeat for each. Reported, not refused; a listed key the config does not change is refused",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication import config
    from replication.checks import validate_env as validate
    from replication.checks.timing import median_step_us
    from replication.outputs import write_text
    from replication.spec import load_spec
    from replication.world.env import MultiUAVEnv

    cfg = config.load(args.config, command="validate-env")
    full_spec = load_spec(args.spec)
    spec = validate.within(full_spec, cfg)  # every entry is checked (an env default included) ...
    judged = validate.judge(full_spec, cfg, args.departure, args.allow_resized, MultiUAVEnv(config=cfg["env"]))
    if judged.problems:
        raise config.ConfigError("invalid --departure:\n  " + "\n  ".join(judged.problems))
    departed, resized = judged.departed, judged.resized
    validate.require_match(judged.refused)
    # ... and only those that bear on this config are listed, so a new optional entry leaves env_spec.json as it is
    summary = validate.report(cfg, validate.applying(spec, cfg), resized, departed=departed)
    write_text(args.out, json.dumps(summary, sort_keys=True, indent=1) + "\n")
    # A log line beside the check, not a benchmark (`bench` times the step at its default, 5 rounds of 2 000 steps,
    # 3 CPU s): the better of 2 rounds of 1 000, since every run config of every DAG validates its env
    step_us = median_step_us(MultiUAVEnv(config=cfg["env"]), steps=1000, rounds=2)
    for mismatch in resized:
        print(f"resized (allowed): {mismatch}")
    for mismatch in departed:
        print(f"departure (listed): {mismatch}")
    rollouts = summary["random_policy"]
    mix = ", ".join(f"{k} {v}" for k, v in rollouts["outcomes"].items())
    print(
        f"config and env match the paper on {len(spec) - len(resized) - len(departed)} of {len(spec)} values;"
        " check_env passed"
    )
    print(f"{len(summary['assumptions'])} assumed env values (not in the spec)")
    print(f"random policy, {rollouts['episodes']} episodes: {mix}; mean length {rollouts['mean_length']:.1f} steps")
    print(f"median env step: {step_us:.1f} µs")
    print(f"wrote {args.out}")
    return 0
