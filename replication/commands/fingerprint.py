"""``fingerprint``: the sha256 of every output of a smoke DAG's results folder, as the committed fingerprint holds
them; ``--check`` compares with the committed one and names every file that differs (exit 1 if any)."""

from __future__ import annotations

import argparse


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("fingerprint", help="hash a smoke DAG's outputs, or check them", description=__doc__)
    p.add_argument("results", help="the smoke DAG's results folder, e.g. results/smoke")
    p.add_argument(
        "--check",
        action="store_true",
        help="compare with tests/fingerprint/<profile>.<vendor>.sha256 (this CPU's vendor)",
    )
    p.add_argument("--root", default=".", help="the repository holding tests/fingerprint/; default: here")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from replication import numeric_profile
    from replication.checks import doctor, fingerprint
    from replication.errors import RunFileError

    results = Path(args.results)
    if not results.is_dir():
        raise RunFileError(f"{results}: no such results folder; run the smoke DAG first")
    digests = fingerprint.hashes(results)
    profile = numeric_profile.in_effect()["name"]
    machine = doctor.cpu()
    if not args.check:
        header = (
            "sha256 of every output of `snakemake -j2 --configfile tests/smoke.yaml` (results/smoke), "
            f"numeric profile {profile}\n"
            "left out: provenance.json (wall times) and .rrd recordings (time-based ids); regenerate with\n"
            f"python -m replication fingerprint results/smoke > {fingerprint.path_for(profile, machine['vendor'])}\n"
            f"{doctor.MADE_ON}{machine['model']} ({machine['vendor']}, torch capability {machine['torch_capability']})"
        )
        print(fingerprint.to_text(digests, header), end="")
        return 0
    committed = fingerprint.path_for(profile, machine["vendor"], args.root)
    if not committed.is_file():
        raise RunFileError(
            f"{committed}: no committed fingerprint for numeric profile {profile!r} on a {machine['vendor']} CPU"
        )
    lines = fingerprint.differences(fingerprint.read(committed), digests)
    print("\n".join(lines) if lines else f"{len(digests)} files: the committed bytes ({committed})")
    return 1 if lines else 0
