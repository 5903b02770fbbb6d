"""``python -m replication <command>``: the entry point of every DAG rule.

Each command lives in a module of ``replication.commands`` that exposes ``add_parser(subparsers)``,
which registers the subcommand and sets ``func`` to the callable taking the parsed arguments.
Every user-facing failure is a :class:`~replication.errors.ReplicationError`, caught here and only here:
printed as ``error: <message>`` (config problems one line per problem, before any work starts), exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from replication import numeric_profile
from replication.errors import ReplicationError

# Subcommand -> the module that registers it. Only the module of the command being run is imported, so a
# training job does not load plotting or recording libraries (and `--help` stays fast).
COMMANDS = {
    "validate-env": "replication.commands.validate_env",
    "train": "replication.commands.train",
    "bench": "replication.commands.bench",
    "critic-bench": "replication.commands.critic_bench",
    "aggregate": "replication.commands.aggregate",
    "figure": "replication.commands.figures",
    "diagnostics-figure": "replication.commands.diagnostics",
    "table": "replication.commands.table",
    "claims": "replication.commands.claims",
    "summary": "replication.commands.summary",
    "critic-adds": "replication.commands.critic_adds",
    "soft-return": "replication.commands.soft_return",
    "straight-overlap": "replication.commands.straight_overlap",
    "redraw": "replication.commands.redraw",
    "verdicts": "replication.commands.verdicts",
    "record": "replication.commands.record",
    "reference": "replication.commands.evaluate",
    "final-eval": "replication.commands.evaluate",
    "episode-figure": "replication.commands.episode_figures",
    "attention-figure": "replication.commands.episode_figures",
    "peer": "replication.commands.peer",
    "imitation": "replication.commands.peer",
    "peer-table": "replication.commands.peer_table",
    "departures": "replication.commands.departures",
    "team-size": "replication.commands.team_size",
    "doctor": "replication.commands.doctor",
    "agree": "replication.commands.agree",
    "diff": "replication.commands.diff",
    "fingerprint": "replication.commands.fingerprint",
    "scenario-index": "replication.commands.scenario_index",
}
ERROR_STATUS = 2
DIAGNOSES_THE_PROFILE = {"doctor"}  # runs, and says so, where the numeric profile is not in effect


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The full parser, or (``command`` given) one whose only real subparser is that command's."""
    parser = argparse.ArgumentParser(
        prog="python -m replication",
        description="Replication of multi-UAV path planning with SAC and a multi-head attention critic.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="<command>")
    modules = sorted(set(COMMANDS.values())) if command not in COMMANDS else [COMMANDS[command]]
    for module in modules:
        importlib.import_module(module).add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser(argv[0] if argv else None).parse_args(argv)
    try:
        if args.command not in DIAGNOSES_THE_PROFILE:
            numeric_profile.require()
        return int(args.func(args) or 0)
    except ReplicationError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return ERROR_STATUS


if __name__ == "__main__":
    sys.exit(main())
