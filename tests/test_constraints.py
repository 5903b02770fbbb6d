"""constraints.txt pins the whole tested software stack: every package that `replication[test]` pulls in.

Run as a script to print the current environment's set in constraints.txt's format:
    python tests/test_constraints.py > constraints.txt
"""

import re
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parent.parent
HEADER = (
    "# The full tested software stack: every package that `pip install -e '.[test]'` installs, at the versions the\n"
    "# tests and the committed figures were made with. Used by both README commands and .ci/run (-c constraints.txt).\n"
    "# Regenerate in the test environment: python tests/test_constraints.py > constraints.txt\n"
)


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def installed_closure(root: str = "replication", extras: frozenset = frozenset({"test"})) -> dict[str, str]:
    """{package: version} of everything installed to satisfy ``root[extras]``, transitively (root excluded)."""
    found: dict[str, set[str]] = {}
    todo = [(root, set(extras))]
    while todo:
        name, wanted = todo.pop()
        try:
            dist = metadata.distribution(name)
        except metadata.PackageNotFoundError:
            continue  # an optional dependency that is not installed
        key = canonical(dist.metadata["Name"])
        if key in found and wanted <= found[key]:
            continue
        found[key] = found.get(key, set()) | wanted
        for line in dist.requires or []:
            req = Requirement(line)
            if req.marker is None or any(req.marker.evaluate({"extra": e}) for e in (wanted or {""})):
                todo.append((req.name, set(req.extras)))
    found.pop(canonical(root))
    return {key: metadata.version(key).split("+")[0] for key in sorted(found)}  # 2.13.0+cpu is pinned as 2.13.0


def pinned() -> dict[str, str]:
    pins = {}
    for line in (ROOT / "constraints.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, version = line.split("==")
            pins[canonical(name)] = version.strip()
    return pins


def test_constraints_pin_exactly_the_installed_dependency_closure():
    closure, pins = installed_closure(), pinned()
    missing = {k: v for k, v in closure.items() if k not in pins}
    assert not missing, f"installed but not pinned in constraints.txt: {missing}"
    differ = {k: (pins[k], v) for k, v in closure.items() if pins[k] != v}
    assert not differ, f"constraints.txt pins (pinned, installed) differ: {differ}"
    stale = sorted(set(pins) - set(closure))
    assert not stale, f"constraints.txt pins packages the project does not pull in: {stale}"


def test_direct_dependencies_agree_with_pyproject():
    pins = pinned()
    dist = metadata.distribution("replication")
    for line in dist.requires or []:
        req = Requirement(line)
        exact = [s.version for s in req.specifier if s.operator == "=="]
        assert exact and pins[canonical(req.name)] == exact[0], f"{req}: constraints.txt has {pins.get(req.name)}"


if __name__ == "__main__":
    print(HEADER + "".join(f"{k}=={v}\n" for k, v in installed_closure().items()), end="")
