"""One module per CLI subcommand: argument parsing and file plumbing only; the work lives elsewhere."""

import argparse


def add_config_argument(parser: argparse.ArgumentParser) -> None:
    """``--config FILE``, repeatable: later files override earlier ones key by key."""
    parser.add_argument(
        "--config",
        action="append",
        required=True,
        metavar="FILE",
        help="YAML config file; repeat to merge several, later files win key by key",
    )


def fields(token: str, parts: int, flag: str) -> list[str]:
    """A ``A:B[:C]`` command-line token split into its ``parts`` fields; ConfigError naming the flag otherwise."""
    from replication.errors import ConfigError

    split = token.split(":")
    if len(split) != parts:
        raise ConfigError(f"{flag}: got {token!r}, expected {parts} fields separated by ':'")
    return split


def runs_by_name(tokens: list[str], flag: str = "--run") -> dict[str, list[str]]:
    """``NAME:DIR`` tokens grouped by name, in their order: each scenario's (or team's) run directories."""
    runs: dict[str, list[str]] = {}
    for token in tokens:
        name, run_dir = fields(token, 2, flag)
        runs.setdefault(name, []).append(run_dir)
    return runs
