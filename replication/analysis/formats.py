"""How the tables print numbers and cells: fixed formats, so the same inputs give the same bytes."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd


def format_number(x: float) -> str:
    """Four significant digits, no negative zero; NaN as an em dash."""
    if x is None or not np.isfinite(x):
        return "\u2014"
    text = f"{float(x):.4g}"
    return "0" if text in ("-0", "0") else text


def csv_text(frame: pd.DataFrame) -> str:
    """The CSV of a results table: no index, six significant digits, LF line ends."""
    buf = io.StringIO()
    frame.to_csv(buf, index=False, float_format="%.6g", lineterminator="\n")
    return buf.getvalue()
