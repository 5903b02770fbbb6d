"""How every output file is written: atomically, and for figures byte-deterministically.

Atomic: write to a temporary file beside the target, then rename over it. A killed process never leaves a
file that looks complete, and a failed write never clobbers the old one.

Figures (learning curves and episode figures alike) are saved with :data:`FIGURE_RC`: a fixed font
(DejaVu Sans, shipped with matplotlib), SVG text as paths with a fixed hash salt and no date, PNG without the
Software tag, so the same figure always gives the same bytes. matplotlib is imported only to save a figure.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

DPI = 150
FIGURE_RC = {
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "font.size": 10,
    "svg.fonttype": "path",
    "svg.hashsalt": "replication-figures",
    "path.simplify": False,
    "axes.unicode_minus": True,
    "savefig.dpi": DPI,
    "figure.dpi": DPI,
}


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces ``path``, on error it is removed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp_path = Path(tmp)
    umask = os.umask(0)
    os.umask(umask)
    tmp_path.chmod(0o666 & ~umask)  # mkstemp makes 0600 files; outputs get the usual permissions
    try:
        yield tmp_path
        os.replace(tmp_path, path)
    finally:
        tmp_path.unlink(missing_ok=True)


def write_text(path: str | Path, text: str) -> None:
    """Atomically write a text file."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def save_figure(fig: Any, png: str | Path | None, svg: str | Path | None) -> None:
    """Write a matplotlib ``Figure`` atomically as PNG and/or SVG with no timestamps or version tags."""
    import matplotlib

    with matplotlib.rc_context(FIGURE_RC):
        if png is not None:
            with atomic_path(png) as tmp:
                fig.savefig(tmp, format="png", dpi=DPI, metadata={"Software": None})
        if svg is not None:
            with atomic_path(svg) as tmp:
                fig.savefig(tmp, format="svg", metadata={"Date": None})
