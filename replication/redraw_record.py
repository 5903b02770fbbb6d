"""What a redraw drew: per figure, the sha256 of its source data, its PNG and its SVG, under a key of the drawing
code and the libraries that drew them (``<folder>/redrawn.sha256``, written by ``redraw FOLDER``).

``redraw --check`` needs to draw again only a figure whose source data or drawing code changed since: with the same
source bytes, code and libraries, the drawing gives the recorded bytes (it is deterministic; the committed figures
are the proof), so comparing the committed files' sha256 with the record's answers the check for the rest. The
record holds for this machine's fonts and rasteriser only if a drawn figure says so: ``redraw`` draws one figure of
each kind anyway and trusts the record only if each gives the recorded bytes (docs/redraw.md).
"""

from __future__ import annotations

import ast
import hashlib
import sys
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

FILE_NAME = "redrawn.sha256"
DRAWING_ROOT = "replication.commands.redraw"  # the closure of its imports is the drawing code
LIBRARIES = ("matplotlib", "numpy", "pandas", "pillow", "contourpy", "kiwisolver", "fonttools", "pyparsing")
KEY_LINE = "# drawing code and libraries: "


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


def drawing_modules(root: str = DRAWING_ROOT) -> dict[str, Path]:
    """{module: source file} of every ``replication`` module the redraw can import, found by reading the sources."""
    modules: dict[str, Path] = {}
    parts = root.split(".")
    todo = [".".join(parts[:i]) for i in range(1, len(parts) + 1)]
    while todo:
        name = todo.pop()
        path = _source(name)
        if name in modules or path is None:
            continue
        modules[name] = path
        todo.extend(_imported(name, path) - modules.keys())
    return dict(sorted(modules.items()))


def code_key() -> str:
    """sha256 of the drawing code's sources, Python's and the libraries' versions, and the matplotlibrc in effect."""
    import matplotlib

    parts = [f"python {sys.version_info.major}.{sys.version_info.minor}"]
    parts += [f"{lib} {metadata.version(lib)}" for lib in LIBRARIES]
    parts += [f"{name} {digest(path.read_bytes())}" for name, path in drawing_modules().items()]
    parts.append(f"matplotlibrc {digest(Path(matplotlib.matplotlib_fname()).read_bytes())}")
    return digest("\n".join(parts).encode())


def read(folder: Path) -> tuple[str | None, dict[str, Drawn]]:
    """(code key, {figure path relative to ``folder``: what it drew}) of ``folder``'s record; (None, {}) if none."""
    path = Path(folder) / FILE_NAME
    if not path.is_file():
        return None, {}
    key, entries = None, {}
    for line in path.read_text().splitlines():
        if line.startswith(KEY_LINE):
            key = line[len(KEY_LINE) :]
        elif line and not line.startswith("#"):
            source, png, svg, name = line.split(maxsplit=3)
            entries[name] = Drawn(source, png, svg)
    return key, entries


def write(folder: Path, key: str, entries: dict[str, Drawn]) -> None:
    """``folder``'s record: the code key, then one ``source png svg ./path`` line per figure, sorted by path."""
    from replication.outputs import write_text

    lines = [
        "# what `python -m replication redraw` drew here: per figure, the sha256 of its source data, PNG and SVG",
        "# (replication/redraw_record.py; `redraw --check` draws again only what changed since)",
        KEY_LINE + key,
        *(f"{d.source}  {d.png}  {d.svg}  {name}" for name, d in sorted(entries.items())),
    ]
    write_text(Path(folder) / FILE_NAME, "\n".join(lines) + "\n")
