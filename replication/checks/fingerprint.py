"""The smoke DAG's fingerprint: the sha256 of every output it writes, to check that a machine gives the same bytes.

``tests/fingerprint/<profile>.<vendor>.sha256`` holds one line per file (``sha256  ./relative/path``, as
``sha256sum`` prints it) under ``results/smoke``, made under that numeric profile on a CPU of that vendor (its
``vendor_id``: MKL's AVX2 branch is the vendor's own, so the bytes are per vendor; docs/numeric_profile.md). Files
whose bytes differ between identical runs on one machine are left out: provenance.json (wall times) and .rrd
recordings (time-based ids); so are logs, benchmarks and snakemake's own folders.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from pathlib import Path

FOLDER = Path("tests") / "fingerprint"  # one <profile>.<vendor>.sha256 per numeric profile and CPU vendor
VOLATILE_NAMES = ("provenance.json",)
VOLATILE_SUFFIXES = (".rrd",)
SKIPPED_DIRS = ("logs", "benchmarks", ".snakemake", "checkpoints")


def path_for(profile: str, vendor: str, root: Path | str = ".") -> Path:
    """Where the fingerprint of ``profile`` made on a ``vendor`` CPU (``GenuineIntel``, ``AuthenticAMD``) lives in
    the repository at ``root``."""
    return Path(root) / FOLDER / f"{profile}.{vendor}.sha256"


def vendors(profile: str, root: Path | str = ".") -> list[str]:
    """The CPU vendors a fingerprint of ``profile`` is committed for, sorted."""
    return sorted(p.name.split(".")[1] for p in (Path(root) / FOLDER).glob(f"{profile}.*.sha256"))


def _kept(relative: Path) -> bool:
    return not (
        relative.name in VOLATILE_NAMES
        or relative.suffix in VOLATILE_SUFFIXES
        or any(part in SKIPPED_DIRS for part in relative.parts[:-1])
    )


def hashes(results: Path | str) -> dict[str, str]:
    """{"./relative/path": sha256} of every kept file under ``results``, sorted by path."""
    results = Path(results)
    files = sorted(p for p in results.rglob("*") if p.is_file() and _kept(p.relative_to(results)))
    return {f"./{p.relative_to(results).as_posix()}": hashlib.sha256(p.read_bytes()).hexdigest() for p in files}


def to_text(digests: Mapping[str, str], header: str) -> str:
    """The fingerprint file: ``header`` as comment lines, then ``sha256  path`` lines."""
    comments = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return comments + "".join(f"{digest}  {path}\n" for path, digest in sorted(digests.items()))


def read(path: Path | str) -> dict[str, str]:
    """{path: sha256} of a fingerprint file (comment lines skipped)."""
    out = {}
    for line in Path(path).read_text().splitlines():
        if line and not line.startswith("#"):
            digest, name = line.split(maxsplit=1)
            out[name] = digest
    return out


def differences(expected: Mapping[str, str], actual: Mapping[str, str]) -> list[str]:
    """One line per file that differs, is missing or is new; empty when the bytes are the committed ones."""
    lines = [f"differs: {p}" for p in sorted(expected) if p in actual and actual[p] != expected[p]]
    lines += [f"missing: {p}" for p in sorted(set(expected) - set(actual))]
    lines += [f"new:     {p}" for p in sorted(set(actual) - set(expected))]
    return lines
