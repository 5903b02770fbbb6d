"""How the tables print numbers and cells: one formatter per kind of quantity, fixed formats, so the same
inputs give the same bytes and a reader sees rates as percentages, counts as grouped integers and no
scientific notation. The CSVs keep full precision (``csv_text``)."""

from __future__ import annotations

import io
import math

import numpy as np
import pandas as pd

DASH = "\u2014"  # a missing value
SIGNIFICANT = 3  # digits of a general quantity below GROUPED
GROUPED = 1000  # from here on a quantity prints as a grouped integer
RATE_DECIMALS = 1  # of a percentage (a rate) or of percentage points (a difference of rates)
SHARE_DECIMALS = 2  # of a probability

# The metric columns whose values are rates (shares of episodes, or of the world grid) besides every ``*_rate``.
RATE_METRICS = frozenset({"success", "collision", "coverage"})


def _missing(x) -> bool:
    return x is None or not np.isfinite(float(x))


def decimals_of(x: float) -> int:
    """The decimals that show ``x`` to SIGNIFICANT digits (none from GROUPED on): the precision its bounds share."""
    if _missing(x) or x == 0 or abs(x) >= GROUPED:
        return 0
    return max(0, SIGNIFICANT - 1 - math.floor(math.log10(abs(float(x)))))


def _fixed(x: float, decimals: int, signed: bool = False) -> str:
    """``x`` with ``decimals`` decimals, thousands grouped, no negative zero; ``signed`` adds a + to a positive."""
    text = f"{float(x):{'+' if signed else ''},.{decimals}f}"
    return text.lstrip("+-") if float(text.replace(",", "")) == 0 else text


def format_number(x: float, decimals: int | None = None, signed: bool = False) -> str:
    """A general quantity (a return, steps, a slope): SIGNIFICANT digits, a grouped integer from GROUPED on."""
    if _missing(x):
        return DASH
    return _fixed(x, decimals_of(x) if decimals is None else decimals, signed)


def format_count(x: float) -> str:
    """A count or a cost (episodes, env steps, GFLOP, seconds): a grouped integer."""
    return DASH if _missing(x) else _fixed(round(float(x)), 0)


def _percent(x: float, signed: bool = False) -> str:
    """A rate (0–1) in percent, RATE_DECIMALS decimals, no unit: the number of a rate, a point difference, a bound."""
    return DASH if _missing(x) else _fixed(100 * float(x), RATE_DECIMALS, signed)


def format_rate(x: float) -> str:
    """A rate (0–1) as a percentage: 0.159 → 15.9%."""
    return DASH if _missing(x) else _percent(x) + "%"


def format_share(x: float) -> str:
    """A probability (0–1), SHARE_DECIMALS decimals: 0.7 → 0.70."""
    return DASH if _missing(x) else _fixed(x, SHARE_DECIMALS)


def _interval(low: float, high: float, shown) -> str:
    return f"[{shown(low)}, {shown(high)}]"


def format_number_ci(
    estimate: float, low: float, high: float, signed: bool = False, decimals: int | None = None
) -> str:
    """A general quantity with its CI, all three at one precision (SIGNIFICANT digits of the largest of them):
    8.30 [6.47, 9.91], -0.09 [-4.56, +4.37]."""
    if _missing(estimate):
        return DASH
    d = decimals
    if d is None:
        d = decimals_of(max(abs(float(v)) for v in (estimate, low, high) if not _missing(v)))
    return f"{format_number(estimate, d, signed)} {_interval(low, high, lambda v: format_number(v, d, signed))}"


def format_rate_ci(estimate: float, low: float, high: float) -> str:
    """A rate with its CI, bounds in the same percentage units: 15.9% [14.6, 17.1]."""
    return DASH if _missing(estimate) else f"{format_rate(estimate)} {_interval(low, high, _percent)}"


def format_points(x: float) -> str:
    """A difference of two rates in percentage points, signed: +1.2 pp."""
    return DASH if _missing(x) else _percent(x, signed=True) + " pp"


def format_points_ci(estimate: float, low: float, high: float) -> str:
    """A difference of rates with its CI in percentage points: +1.2 pp [-2.0, +5.4]."""
    if _missing(estimate):
        return DASH
    return f"{format_points(estimate)} {_interval(low, high, lambda v: _percent(v, signed=True))}"


def format_share_ci(estimate: float, low: float, high: float) -> str:
    """A probability with its CI: 0.68 [0.32, 1.00]."""
    return DASH if _missing(estimate) else f"{format_share(estimate)} {_interval(low, high, format_share)}"


def is_rate(metric: str) -> bool:
    """Whether a metric column holds a rate (printed as a percentage, its differences in points)."""
    column = metric.split(".")[-1]
    return column in RATE_METRICS or column.endswith("_rate")


def csv_number(x: float) -> str:
    """A number inside a CSV's text cell (a claim's note, the verdicts' success row): four significant digits,
    as those cells have always been written, so the CSVs keep their bytes."""
    if _missing(x):
        return DASH
    text = f"{float(x):.4g}"
    return "0" if text in ("-0", "0") else text


def csv_text(frame: pd.DataFrame) -> str:
    """The CSV of a results table: no index, six significant digits, LF line ends."""
    buf = io.StringIO()
    frame.to_csv(buf, index=False, float_format="%.6g", lineterminator="\n")
    return buf.getvalue()
