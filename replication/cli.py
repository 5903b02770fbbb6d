"""``python -m replication <command>``: the entry point of every DAG rule.

Each command lives in the module that owns its idea; that module exposes ``add_parser(subparsers)``,
which registers the subcommand and sets ``func`` to the callable taking the parsed arguments.
Config problems are reported as one line per problem, before any work starts.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from replication.config import ConfigError

COMMAND_MODULES = (
    "replication.commands.train",
    "replication.commands.bench",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m replication",
        description="Replication of multi-UAV path planning with SAC and a multi-head attention critic.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="<command>")
    for name in COMMAND_MODULES:
        importlib.import_module(name).add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
