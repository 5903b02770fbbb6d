"""What this machine is, numerically: its CPU's features, the numeric profile in effect, the installed libraries
against ``constraints.txt``, and whether the committed smoke fingerprint (so the committed results) should hold here.
"""

from __future__ import annotations

import platform
import re
from importlib import metadata
from pathlib import Path

from replication import numeric_profile
from replication.checks import fingerprint

X86_64 = ("x86_64", "AMD64")
NEEDED_FEATURES = ("AVX2", "FMA3")  # what the profile pins every CPU down to
SHOWN_FEATURES = ("AVX2", "FMA3", "AVX512F", "X86_V3", "X86_V4")
MADE_ON = "made on: "  # the fingerprint header line naming the CPU it was made on
# Why a fingerprint is per CPU vendor (tests/fingerprint/<profile>.<vendor>.sha256), as measured on an Intel host
# against the AMD host's fingerprints (docs/numeric_profile.md): MKL's AVX2 branch is the vendor's own.
ACROSS_VENDORS = {
    "avx2": "an Intel Xeon (AVX-512) host gave other bytes than the AMD EPYC fingerprint under it, in 34 of its 56 "
    "files (every trained one: MKL's AVX2 branch is the vendor's own)",
    "compatible": "an Intel Xeon (AVX-512) host gave the AMD EPYC fingerprint's bytes under it in 53 of its 56 "
    "files, every SAC run's included, but not the imitation reference's evaluation (3 files)",
}


def _cpuinfo(field: str) -> str | None:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith(field):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def cpu() -> dict:
    """The CPU as the libraries see it: architecture, vendor, model, numpy's features and torch's capability."""
    import torch
    from numpy._core._multiarray_umath import __cpu_features__

    return {
        "arch": platform.machine(),
        "vendor": _cpuinfo("vendor_id"),
        "model": _cpuinfo("model name"),
        "features": {f: bool(__cpu_features__.get(f)) for f in SHOWN_FEATURES},
        "torch_capability": torch.backends.cpu.get_cpu_capability(),
    }


def pinned_versions(constraints: Path) -> dict[str, str]:
    """{package: version} of every ``name==version`` line of a constraints file."""
    pins = {}
    for line in constraints.read_text().splitlines():
        match = re.match(r"^([A-Za-z0-9_.\-]+)==([^\s;#]+)", line.strip())
        if match:
            pins[match[1].lower()] = match[2]
    return pins


def version_mismatches(pins: dict[str, str]) -> list[str]:
    """One line per pinned package installed at another version or not at all: ``torch 2.12.0 (pinned 2.13.0)``."""
    lines = []
    for package, pinned in sorted(pins.items()):
        try:
            installed = metadata.version(package)
        except metadata.PackageNotFoundError:
            installed = None
        if installed is None or installed.split("+")[0] != pinned.split("+")[0]:
            lines.append(f"{package} {installed or 'not installed'} (pinned {pinned})")
    return lines


def made_on(fingerprint_file: Path) -> str | None:
    """The CPU a fingerprint file says it was made on."""
    for line in fingerprint_file.read_text().splitlines():
        if line.startswith("# " + MADE_ON):
            return line[len("# " + MADE_ON) :]
    return None


def expectation(machine: dict, mismatches: list[str], root: Path) -> tuple[bool, str]:
    """(expected, why): whether this machine should give the committed fingerprint's bytes, and the reason."""
    profile = numeric_profile.in_effect()
    problems = numeric_profile.problems()
    if machine["arch"] not in X86_64:
        return False, f"not x86-64 ({machine['arch']}): bytes cannot match; `python -m replication agree` compares"
    missing = [f for f in NEEDED_FEATURES if not machine["features"][f]]
    if missing:
        return False, f"this CPU lacks {', '.join(missing)}, which the numeric profile pins every CPU down to"
    if profile.get("exploratory"):
        return False, "the numeric profile is off (native): exploratory outputs, the CPU's own code paths"
    if problems:
        return False, "the numeric profile is not in effect: " + "; ".join(problems)
    if mismatches:
        return False, "libraries differ from constraints.txt: " + ", ".join(mismatches)
    committed = fingerprint.path_for(profile["name"], machine["vendor"], root)
    if not committed.is_file():
        made = fingerprint.vendors(profile["name"], root)
        return False, (
            f"no fingerprint of profile {profile['name']!r} made on a {machine['vendor']} CPU is committed "
            f"({committed.name}; made on: {', '.join(made) or 'none'}), and bytes do not hold across vendors"
            + (f": {ACROSS_VENDORS[profile['name']]}" if profile["name"] in ACROSS_VENDORS else "")
            + "; the suite replays the smoke DAG here instead"
        )
    return True, (
        f"x86-64 with AVX2 and FMA, profile {profile['name']!r}, the pinned libraries, a {machine['vendor']} CPU "
        f"(fingerprint made on {made_on(committed) or 'an unnamed CPU'})"
    )


def report(root: Path | str = ".") -> tuple[str, bool]:
    """The doctor's report, and whether the committed bytes are expected here."""
    root = Path(root)
    machine = cpu()
    constraints = root / "constraints.txt"
    mismatches = version_mismatches(pinned_versions(constraints)) if constraints.is_file() else []
    expected, why = expectation(machine, mismatches, root)
    profile = numeric_profile.in_effect()
    features = ", ".join(f"{f} {'yes' if on else 'no'}" for f, on in machine["features"].items())
    lines = [
        f"cpu:       {machine['model']} ({machine['vendor']}, {machine['arch']})",
        f"features:  {features}; torch capability {machine['torch_capability']}",
        f"profile:   {profile['name']} ({numeric_profile.PROFILE_VARIABLE}; default {numeric_profile.DEFAULT})",
        *(f"  {v}={value}" for v, value in profile["variables"].items()),
        *(f"  {v}={value} (the site's own, kept)" for v, value in profile.get("site", {}).items()),
        f"libraries: {'as constraints.txt pins them' if not mismatches else '; '.join(mismatches)}"
        + ("" if constraints.is_file() else " (no constraints.txt here: not checked)"),
        f"committed bytes expected here: {'yes' if expected else 'no'}: {why}",
    ]
    return "\n".join(lines) + "\n", expected
