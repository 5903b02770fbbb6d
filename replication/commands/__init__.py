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
