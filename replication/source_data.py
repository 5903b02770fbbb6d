"""A figure's source data: the plotted values in a tidy CSV beside it, from which alone the figure is drawn.

Floats are written in their shortest round-trip form, which pandas (3.x) parses back to the same float64, so a
figure drawn from the file is the figure drawn from the values in memory, to the byte (tests/test_redraw.py).
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from replication.errors import RunFileError
from replication.outputs import write_text

SUFFIX = ".source.csv"  # <stem>.source.csv beside <stem>.png and <stem>.svg


def path_for(figure: str | Path) -> Path:
    """The source data file of a figure (its PNG or SVG path)."""
    figure = Path(figure)
    return figure.with_name(figure.stem + SUFFIX)


def text(frame: pd.DataFrame) -> str:
    buffer = io.StringIO()
    frame.to_csv(buffer, index=False, lineterminator="\n")
    return buffer.getvalue()


def write(frame: pd.DataFrame, path: str | Path) -> None:
    write_text(path, text(frame))


def through(frame: pd.DataFrame, path: str | Path | None, columns: Sequence[str]) -> pd.DataFrame:
    """The source data as the figure is drawn from it: written to ``path`` and read back, or as it is without one."""
    if path is None:
        return frame
    content, back = read_back(frame, columns)
    write_text(path, content)
    return back


def read_back(frame: pd.DataFrame, columns: Sequence[str]) -> tuple[str, pd.DataFrame]:
    """The source data file's text and the frame a figure drawn from that file reads, without writing it: a caller
    that writes several files can draw first, and write nothing if a drawing fails."""
    content = text(frame)
    return content, parse(io.BytesIO(content.encode()), columns, "source data in memory")


def read(path: str | Path, columns: Sequence[str]) -> pd.DataFrame:
    """A source data file back, exactly as written; RunFileError naming the file if it is not one of ``columns``."""
    path = Path(path)
    if not path.is_file():
        raise RunFileError(f"{path}: no such source data file (the figure's plotted values)")
    return parse(path, columns, str(path))


def parse(source: str | Path | io.BytesIO, columns: Sequence[str], name: str) -> pd.DataFrame:
    """Source data from a file or its bytes (``name`` says where from); RunFileError if not one of ``columns``."""
    frame = pd.read_csv(source, keep_default_na=False, na_values=[""])
    if list(frame.columns) != list(columns):
        raise RunFileError(
            f"{name}: columns {', '.join(frame.columns)}, expected {', '.join(columns)} (the figure's source schema)"
        )
    return frame
