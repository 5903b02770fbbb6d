"""What changed in the committed tables between two revisions: every number old -> new, every verdict that moved.

Rows of a CSV are matched by its text columns (variant, metric, claim, regime, policy, ...), leaving out the text
that is a result (a verdict, its note); a number changed where old and new differ by more than the tolerance. A
verdict moved where a row's ``verdict`` is a verdict word on both sides and the words differ.
"""

from __future__ import annotations

import math
from pathlib import PurePosixPath

import pandas as pd

RESULT_TEXT = ("verdict", "note", "replicate_verdicts", "held")  # text columns that are results, not row keys
VERDICT_WORDS = ("supported", "not supported", "inconclusive", "contradicted")
NUMBER_COLUMNS = ["file", "row", "column", "old", "new", "change"]
VERDICT_COLUMNS = ["file", "row", "old", "new"]
ROW_COLUMNS = ["file", "row", "side"]
EMPTY = {  # compare()'s three tables with no rows
    "numbers": pd.DataFrame(columns=NUMBER_COLUMNS),
    "verdicts": pd.DataFrame(columns=VERDICT_COLUMNS),
    "rows": pd.DataFrame(columns=ROW_COLUMNS),
}


def _keyed(frame: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """``frame`` indexed by its key columns plus an occurrence count (so repeated keys stay apart)."""
    text = frame[keys].map(lambda v: "" if pd.isna(v) else str(v))  # an empty key cell reads as ""
    label = text.agg(" / ".join, axis=1) if keys else pd.Series("", index=frame.index)
    occurrence = label.groupby(label).cumcount()
    index = [f"{k}#{n}" if n else k for k, n in zip(label, occurrence, strict=True)]
    return frame.set_axis(index or [f"#{i}" for i in range(len(frame))], axis=0)


def _is_text(column: pd.Series) -> bool:
    return pd.api.types.is_string_dtype(column) or column.dtype == object


def keys_of(old: pd.DataFrame, new: pd.DataFrame) -> list[str]:
    """The text columns both tables share that are not results: what names a row (a claim's ``id`` alone)."""
    if "id" in old.columns and "id" in new.columns:
        return ["id"]
    return [
        c for c in old.columns if c in new.columns and c not in RESULT_TEXT and _is_text(old[c]) and _is_text(new[c])
    ]


def compare(file: str, old: pd.DataFrame, new: pd.DataFrame, tolerance: float = 0.0) -> dict[str, pd.DataFrame]:
    """{"numbers", "verdicts", "rows"}: the changed numbers, the moved verdicts and the rows only one side has."""
    keys = keys_of(old, new)
    a, b = _keyed(old, keys), _keyed(new, keys)
    numbers, verdicts = [], []
    numeric = [c for c in old.columns if c in new.columns and c not in keys and c not in RESULT_TEXT]
    for row in (r for r in a.index if r in b.index):
        for column in numeric:
            x, y = pd.to_numeric(a.at[row, column], errors="coerce"), pd.to_numeric(b.at[row, column], errors="coerce")
            if pd.isna(x) and pd.isna(y):
                continue
            if pd.isna(x) or pd.isna(y) or abs(float(y) - float(x)) > tolerance:
                change = float(y) - float(x) if not (pd.isna(x) or pd.isna(y)) else math.nan
                numbers.append({"file": file, "row": row, "column": column, "old": x, "new": y, "change": change})
        if "verdict" in a.columns and "verdict" in b.columns:
            v, w = a.at[row, "verdict"], b.at[row, "verdict"]
            if v in VERDICT_WORDS and w in VERDICT_WORDS and v != w:
                verdicts.append({"file": file, "row": row, "old": v, "new": w})
    rows = [{"file": file, "row": r, "side": "removed"} for r in a.index if r not in b.index]
    rows += [{"file": file, "row": r, "side": "added"} for r in b.index if r not in a.index]
    return {
        "numbers": pd.DataFrame(numbers, columns=NUMBER_COLUMNS),
        "verdicts": pd.DataFrame(verdicts, columns=VERDICT_COLUMNS),
        "rows": pd.DataFrame(rows, columns=ROW_COLUMNS),
    }


def _number(x) -> str:
    return "—" if pd.isna(x) else f"{float(x):.6g}"


def _by_folder(verdicts: pd.DataFrame, numbers: pd.DataFrame, figures: list[tuple]) -> list[str]:
    """A table of how many verdicts, numbers and figures changed in each figures folder, so a reviewer of a
    re-derivation sees which studies moved before reading their rows."""
    counts: dict[str, list[int]] = {}
    for column, files in enumerate((verdicts["file"], numbers["file"], [path for path, _, _ in figures])):
        for file in files:
            counts.setdefault(str(PurePosixPath(file).parent), [0, 0, 0])[column] += 1
    if not counts:
        return ["None."]
    lines = ["| folder | verdicts moved | numbers changed | figures changed |", "|---|---:|---:|---:|"]
    return lines + [f"| {folder} | {v} | {n} | {f} |" for folder, (v, n, f) in sorted(counts.items())]


def to_markdown(old_name: str, new_name: str, found: dict[str, pd.DataFrame], figures: list[tuple], files: list) -> str:
    """The review report: verdicts that moved first, then rows, numbers and figures that changed (each figure:
    its path, its image in the report's folder or None, and how the image shows the change)."""
    verdicts, numbers, rows = found["verdicts"], found["numbers"], found["rows"]
    lines = [
        f"# What changed: {old_name} → {new_name}",
        "",
        f"{len(verdicts)} verdict(s) moved; {len(numbers)} number(s) changed in "
        f"{numbers['file'].nunique() if len(numbers) else 0} table(s); {len(figures)} figure(s) changed; "
        f"{len(files)} file(s) only on one side.",
        "",
        "## Verdicts that moved",
        "",
    ]
    if verdicts.empty:
        lines.append("None.")
    else:
        lines += ["| table | claim (× regime) | old | new |", "|---|---|---|---|"]
        lines += [f"| {r.file} | {r.row} | {r.old} | **{r.new}** |" for r in verdicts.itertuples()]
    lines += ["", "## By folder", ""] + _by_folder(verdicts, numbers, figures)
    lines += ["", "## Numbers that changed", ""]
    if numbers.empty:
        lines.append("None.")
    else:
        lines += ["| table | row | column | old | new | change |", "|---|---|---|---:|---:|---:|"]
        lines += [
            f"| {r.file} | {r.row} | {r.column} | {_number(r.old)} | {_number(r.new)} | {_number(r.change)} |"
            for r in numbers.itertuples()
        ]
    if not rows.empty:
        lines += ["", "## Rows only on one side", "", "| table | row | |", "|---|---|---|"]
        lines += [f"| {r.file} | {r.row} | {r.side} |" for r in rows.itertuples()]
    lines += ["", "## Figures that changed", ""]
    if not figures:
        lines.append("None.")
    for path, image, shown in figures:
        lines += [f"- `{path}`" + (f": {shown} ![{path}]({image})" if image else " (no image)")]
    if files:
        lines += ["", "## Files only on one side", ""]
        lines += [f"- `{path}` ({side})" for path, side in files]
    return "\n".join(lines) + "\n"
