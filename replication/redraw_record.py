"""What a redraw drew: per figure, the sha256 of its source data, its PNG and its SVG, under a key per figure kind of
the drawing code and the libraries that drew it (``<folder>/redrawn.sha256``, written by ``redraw FOLDER``).

A redraw needs to draw again only a figure whose source data, committed files or kind's drawing code changed since:
with the same source bytes, code and libraries the drawing gives the recorded bytes (it is deterministic; the
committed figures are the proof). Each kind has its own key (the modules its drawing reaches), so a change to one
kind's code redraws that kind alone. The record holds for this machine's fonts and rasteriser only if a drawn figure
says so: ``redraw`` draws one figure of each kind anyway and trusts the record only if each gives the recorded bytes
(docs/redraw.md).
"""

from __future__ import annotations

import ast
import functools
import hashlib
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

FILE_NAME = "redrawn.sha256"
KIND_TABLE = "replication.commands.redraw"  # names each kind's source data and drawing: its own source is in every key
LIBRARIES = ("matplotlib", "numpy", "pandas", "pillow", "contourpy", "kiwisolver", "fonttools", "pyparsing")
KEY_LINE = "# drawing code and libraries of "  # then "<kind>: <key>"


@dataclass(frozen=True)
class Drawn:
    """The sha256 of a figure's source data, and of the PNG and SVG it drew."""

    source: str
    png: str
    svg: str


def digest(data: bytes) -> str:
    """The sha256 of ``data``, as the record and ``sha256sum`` write it."""
    return hashlib.sha256(data).hexdigest()


def _imported(module: str, path: Path) -> set[str]:
    """The ``replication`` modules that ``module``'s source imports anywhere (inside functions too), with their
    packages; a name that is not a module (``from x import function``) is left out."""
    names: set[str] = set()
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_bytes())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: from the package, up level - 1
                up = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(up + ([base] if base else []))
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    found = set()
    for name in names:
        if name != "replication" and not name.startswith("replication."):
            continue
        parts = name.split(".")
        found.update(".".join(parts[:i]) for i in range(1, len(parts)))
        if _source(name) is not None:
            found.add(name)
    return found


def _source(module: str) -> Path | None:
    """The source file of a ``replication`` module, found on disk (nothing imported), or None if it is none."""
    base = Path(__file__).parent.joinpath(*module.split(".")[1:])
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def drawing_modules(roots: Iterable[str]) -> dict[str, Path]:
    """{module: source file} of every ``replication`` module that importing ``roots`` can import (their packages
    included), found by reading the sources."""
    modules: dict[str, Path] = {}
    todo = []
    for root in roots:
        parts = root.split(".")
        todo += [".".join(parts[:i]) for i in range(1, len(parts) + 1)]
    while todo:
        name = todo.pop()
        path = _source(name)
        if name in modules or path is None:
            continue
        modules[name] = path
        todo.extend(_imported(name, path) - modules.keys())
    return dict(sorted(modules.items()))


def keyed_modules(roots: Iterable[str]) -> dict[str, Path]:
    """{module: source file} of what a key over ``roots`` covers: every module they can import, and the kind table."""
    return dict(sorted({KIND_TABLE: _source(KIND_TABLE), **drawing_modules(roots)}.items()))


@functools.cache
def code_key(roots: tuple[str, ...]) -> str:
    """sha256 of the sources of every module ``roots`` can import and of the kind table's own, Python's and the
    libraries' versions, and the matplotlibrc in effect: what draws a kind whose drawing reaches ``roots``."""
    import matplotlib

    parts = [f"python {sys.version_info.major}.{sys.version_info.minor}"]
    parts += [f"{lib} {metadata.version(lib)}" for lib in LIBRARIES]
    parts += [f"{name} {digest(path.read_bytes())}" for name, path in keyed_modules(roots).items()]
    parts.append(f"matplotlibrc {digest(Path(matplotlib.matplotlib_fname()).read_bytes())}")
    return digest("\n".join(parts).encode())


def read(folder: Path) -> tuple[dict[str, str], dict[str, Drawn]]:
    """({kind: code key}, {figure path relative to ``folder``: what it drew}) of ``folder``'s record; ({}, {}) if
    it has none."""
    path = Path(folder) / FILE_NAME
    if not path.is_file():
        return {}, {}
    keys, entries = {}, {}
    for line in path.read_text().splitlines():
        if line.startswith(KEY_LINE):
            kind, _, key = line[len(KEY_LINE) :].partition(": ")
            keys[kind] = key
        elif line and not line.startswith("#"):
            source, png, svg, name = line.split(maxsplit=3)
            entries[name] = Drawn(source, png, svg)
    return keys, entries


def write(folder: Path, keys: dict[str, str], entries: dict[str, Drawn]) -> None:
    """``folder``'s record: one code key line per kind, then one ``source png svg ./path`` line per figure, both
    sorted."""
    from replication.outputs import write_text

    lines = [
        "# what `python -m replication redraw` drew here: per figure, the sha256 of its source data, PNG and SVG",
        "# (replication/redraw_record.py; a redraw draws again only what changed since)",
        *(f"{KEY_LINE}{kind}: {key}" for kind, key in sorted(keys.items())),
        *(f"{d.source}  {d.png}  {d.svg}  {name}" for name, d in sorted(entries.items())),
    ]
    write_text(Path(folder) / FILE_NAME, "\n".join(lines) + "\n")
