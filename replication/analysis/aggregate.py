"""Aggregation: the run directories' ``episodes.csv`` and ``eval.csv`` checked and joined into two tidy tables.

Each run directory (one (variant, seed) training run, see ``replication.learn.train``) is validated before
anything is written: both files present, exactly the contract's columns, every value of the right type and
range, one (variant, seed) per directory, episodes numbered 1..n without gaps, ``success`` agreeing with
``outcome`` and ``env_steps_total`` with the running sum of ``steps``. The first problem found is raised as
a :class:`~replication.errors.RunFileError` naming the file, the column, the row and the value.

The outputs are long tables, one row per (variant, seed, episode), sorted by those keys and written to
parquet with an explicit schema and no pandas metadata or index, so the same inputs give the same bytes.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from replication.contracts import (
    EPISODE_COLUMNS,
    EPISODES_FILE,
    EVAL_COLUMNS,
    EVAL_FILE,
    FINAL_EVAL_COLUMNS,
    FINAL_EVAL_FILE,
    OUTCOMES,
    PROVENANCE_FIELDS,
    PROVENANCE_FILE,
    REFERENCE_COLUMNS,
    ROUND_GFLOP_FIELD,
)
from replication.errors import RunFileError
from replication.outputs import atomic_path

KEYS = ["variant", "seed", "episode"]


# ---------------------------------------------------------------------------------------------- value checks
def _string(value: str) -> str | None:
    return value if value != "" else None


def _integer(value: str) -> int | None:
    try:
        return int(value)
    except ValueError:
        return None


def _real(value: str) -> float | None:
    """A float; the empty string is NaN (pandas writes NaN as an empty field)."""
    if value == "":
        return math.nan
    try:
        return float(value)
    except ValueError:
        return None


# column -> (parser, arrow type, predicate on the parsed value, what the predicate demands)
_Check = tuple[Callable[[str], object], pa.DataType, Callable[[object], bool], str]


def _finite(v) -> bool:
    return math.isfinite(v)


def _unit_or_nan(v) -> bool:
    return math.isnan(v) or 0.0 <= v <= 1.0


def _not_inf(v) -> bool:
    return not math.isinf(v)


EPISODE_CHECKS: dict[str, _Check] = {
    "variant": (_string, pa.string(), lambda v: True, "a non-empty name"),
    "seed": (_integer, pa.int64(), lambda v: v >= 0, "an integer >= 0"),
    "episode": (_integer, pa.int64(), lambda v: v >= 1, "an integer >= 1"),
    "return": (_real, pa.float64(), _finite, "a finite number"),
    "steps": (_integer, pa.int64(), lambda v: v >= 1, "an integer >= 1"),
    "outcome": (_string, pa.string(), lambda v: v in OUTCOMES, f"one of {', '.join(OUTCOMES)}"),
    "success": (_integer, pa.int64(), lambda v: v in (0, 1), "0 or 1"),
    "env_steps_total": (_integer, pa.int64(), lambda v: v >= 1, "an integer >= 1"),
    "coverage": (_real, pa.float64(), _unit_or_nan, "a number in [0, 1] or empty"),
    "critic_loss": (_real, pa.float64(), _not_inf, "a number or empty"),
    "actor_loss": (_real, pa.float64(), _not_inf, "a number or empty"),
    "attention_entropy": (_real, pa.float64(), _not_inf, "a number or empty"),
}
EVAL_CHECKS: dict[str, _Check] = {
    "variant": EPISODE_CHECKS["variant"],
    "seed": EPISODE_CHECKS["seed"],
    "episode": EPISODE_CHECKS["episode"],
    "return": EPISODE_CHECKS["return"],
    "steps": (_real, pa.float64(), lambda v: math.isfinite(v) and v >= 1, "a number >= 1"),
    "success_rate": (_real, pa.float64(), lambda v: 0.0 <= v <= 1.0, "a number in [0, 1]"),
    "coverage": EPISODE_CHECKS["coverage"],
}
assert list(EPISODE_CHECKS) == EPISODE_COLUMNS and list(EVAL_CHECKS) == EVAL_COLUMNS

EPISODES_SCHEMA = pa.schema([(name, check[1]) for name, check in EPISODE_CHECKS.items()])
EVAL_SCHEMA = pa.schema([(name, check[1]) for name, check in EVAL_CHECKS.items()])


def _read_csv(path: Path, checks: dict[str, _Check]) -> pd.DataFrame:
    """Read one run CSV as text and convert it column by column, or raise naming the first bad value."""
    if not path.is_file():
        raise RunFileError(f"{path}: file is missing")
    try:
        raw = pd.read_csv(path, dtype=str, keep_default_na=False, na_filter=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise RunFileError(f"{path}: not a readable CSV file ({type(exc).__name__}: {exc})".strip()) from exc
    columns = list(raw.columns)
    expected = list(checks)
    if columns != expected:
        missing = [c for c in expected if c not in columns]
        extra = [c for c in columns if c not in expected]
        detail = []
        if missing:
            detail.append(f"missing column(s) {', '.join(missing)}")
        if extra:
            detail.append(f"unexpected column(s) {', '.join(extra)}")
        if not detail:
            detail.append(f"columns in the wrong order: {', '.join(columns)}")
        raise RunFileError(f"{path}: {'; '.join(detail)}; expected exactly {', '.join(expected)}")
    if raw.empty:
        raise RunFileError(f"{path}: no data rows")
    out = {}
    for name, (parse, _, ok, demand) in checks.items():
        parsed = []
        for row, text in enumerate(raw[name], start=2):  # row 1 is the header
            value = parse(text)
            if value is None or not ok(value):
                raise RunFileError(f"{path}: column {name}, line {row}: got {text!r}, expected {demand}")
            parsed.append(value)
        out[name] = parsed
    return pd.DataFrame(out)


def _single_run(path: Path, frame: pd.DataFrame) -> tuple[str, int]:
    runs = frame[["variant", "seed"]].drop_duplicates()
    if len(runs) != 1:
        found = ", ".join(f"{v}/{s}" for v, s in runs.itertuples(index=False))
        raise RunFileError(f"{path}: expected one (variant, seed) per run file, found {found}")
    return str(runs.iloc[0, 0]), int(runs.iloc[0, 1])


def read_run(run_dir: str | Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The validated (episodes, eval) tables of one run directory."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise RunFileError(f"{run_dir}: run directory is missing")
    episodes_path, eval_path = run_dir / EPISODES_FILE, run_dir / EVAL_FILE
    episodes = _read_csv(episodes_path, EPISODE_CHECKS)
    evals = _read_csv(eval_path, EVAL_CHECKS)
    run = _single_run(episodes_path, episodes)
    if _single_run(eval_path, evals) != run:
        raise RunFileError(
            f"{eval_path}: holds run {_single_run(eval_path, evals)}, but {episodes_path} holds run {run}"
        )
    numbers = episodes["episode"].to_numpy()
    if not np.array_equal(numbers, np.arange(1, len(numbers) + 1)):
        bad = int(np.flatnonzero(numbers != np.arange(1, len(numbers) + 1))[0])
        raise RunFileError(
            f"{episodes_path}: episodes must be numbered 1..{len(numbers)} in order; line {bad + 2} has episode "
            f"{numbers[bad]}, expected {bad + 1}"
        )
    wrong = episodes["success"] != (episodes["outcome"] == "success").astype(int)
    if wrong.any():
        row = int(np.flatnonzero(wrong.to_numpy())[0])
        raise RunFileError(
            f"{episodes_path}: column success, line {row + 2}: got {episodes['success'].iloc[row]} for outcome "
            f"{episodes['outcome'].iloc[row]!r}"
        )
    cumulative = episodes["steps"].cumsum()
    if not (episodes["env_steps_total"] == cumulative).all():
        row = int(np.flatnonzero((episodes["env_steps_total"] != cumulative).to_numpy())[0])
        raise RunFileError(
            f"{episodes_path}: column env_steps_total, line {row + 2}: got {episodes['env_steps_total'].iloc[row]}, "
            f"expected the running sum of steps ({cumulative.iloc[row]})"
        )
    eval_numbers = evals["episode"]
    if eval_numbers.duplicated().any() or not eval_numbers.is_monotonic_increasing:
        raise RunFileError(f"{eval_path}: column episode must be strictly increasing, got {list(eval_numbers)}")
    if eval_numbers.iloc[-1] > len(numbers):
        raise RunFileError(
            f"{eval_path}: evaluation at episode {eval_numbers.iloc[-1]}, but {episodes_path} has only "
            f"{len(numbers)} episodes"
        )
    return episodes, evals


def aggregate(run_dirs: Iterable[str | Path]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """All runs' episodes and evaluations, each one long table sorted by (variant, seed, episode)."""
    run_dirs = [Path(d) for d in run_dirs]
    if not run_dirs:
        raise RunFileError("no run directories given")
    episodes, evals, seen = [], [], {}
    for run_dir in run_dirs:
        ep, ev = read_run(run_dir)
        run = (str(ep["variant"].iloc[0]), int(ep["seed"].iloc[0]))
        if run in seen:
            raise RunFileError(f"{run_dir}: run {run[0]} seed {run[1]} already read from {seen[run]}")
        seen[run] = run_dir
        episodes.append(ep)
        evals.append(ev)
    return _sorted(pd.concat(episodes, ignore_index=True)), _sorted(pd.concat(evals, ignore_index=True))


def _sorted(frame: pd.DataFrame) -> pd.DataFrame:
    return frame.sort_values(KEYS, kind="mergesort").reset_index(drop=True)


# ---------------------------------------------------------------------------------------------- parquet
def to_arrow(frame: pd.DataFrame, schema: pa.Schema) -> pa.Table:
    """An arrow table with exactly ``schema``: no pandas metadata, no index, NaN kept as NaN."""
    arrays = []
    for field in schema:
        values = frame[field.name]
        if pa.types.is_string(field.type):
            arrays.append(pa.array([str(v) for v in values], type=field.type))
        else:
            arrays.append(pa.array(values.to_numpy(dtype=field.type.to_pandas_dtype()), type=field.type))
    return pa.Table.from_arrays(arrays, schema=schema)


def write_parquet(path: str | Path, frame: pd.DataFrame, schema: pa.Schema) -> None:
    """Atomically write ``frame`` as parquet; the same frame always gives the same bytes."""
    table = to_arrow(frame, schema)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, compression="zstd", write_statistics=True)


def _read_parquet(path: str | Path, schema: pa.Schema, what: str) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise RunFileError(f"{path}: {what} table is missing (run `python -m replication aggregate` first)")
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as exc:
        raise RunFileError(f"{path}: not a readable parquet file ({exc})") from exc
    missing = [f.name for f in schema if f.name not in table.column_names]
    if missing:
        raise RunFileError(f"{path}: missing column(s) {', '.join(missing)} of the {what} table")
    frame = table.select(schema.names).to_pandas()
    if frame.empty:
        raise RunFileError(f"{path}: the {what} table has no rows")
    return frame


def load_episodes(path: str | Path) -> pd.DataFrame:
    """The aggregated episodes table written by :func:`write_parquet`."""
    return _read_parquet(path, EPISODES_SCHEMA, "episodes")


def load_eval(path: str | Path) -> pd.DataFrame:
    """The aggregated evaluation table written by :func:`write_parquet`."""
    return _read_parquet(path, EVAL_SCHEMA, "eval")


# ---------------------------------------------------------------------------------------------- provenance
def read_provenance(run_dirs: Sequence[str | Path]) -> pd.DataFrame:
    """The timing fields of each run's ``provenance.json``, and the GFLOP of an update round where a run recorded it
    (NaN for a run that did not): one row per run, sorted by (variant, seed)."""
    rows = []
    for run_dir in run_dirs:
        path = Path(run_dir) / PROVENANCE_FILE
        if not path.is_file():
            raise RunFileError(f"{path}: file is missing")
        try:
            data = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise RunFileError(f"{path}: not a readable JSON file ({exc})") from exc
        missing = [k for k in PROVENANCE_FIELDS if not isinstance(data, dict) or k not in data]
        if missing:
            raise RunFileError(f"{path}: missing field(s) {', '.join(missing)}")
        rows.append({k: data[k] for k in (*PROVENANCE_FIELDS, ROUND_GFLOP_FIELD) if k in data})
    recorded = [ROUND_GFLOP_FIELD] if any(ROUND_GFLOP_FIELD in row for row in rows) else []
    frame = pd.DataFrame(rows, columns=[*PROVENANCE_FIELDS, *recorded])
    return frame.sort_values(["variant", "seed"], kind="mergesort").reset_index(drop=True)


# ------------------------------------------------------------------------------------- held-out evaluations
def read_table(path: str | Path, columns: Sequence[str], what: str) -> pd.DataFrame:
    """A CSV with exactly ``columns``, or RunFileError naming the file and what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise RunFileError(f"{path}: {what} is missing")
    try:
        frame = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise RunFileError(f"{path}: not a readable CSV file ({type(exc).__name__})") from exc
    if list(frame.columns) != list(columns) or frame.empty:
        raise RunFileError(f"{path}: expected a non-empty {what} with columns {', '.join(columns)}")
    return frame


def load_reference(path: str | Path) -> pd.DataFrame:
    """reference.csv: one row per reference controller on the held-out set."""
    return read_table(path, REFERENCE_COLUMNS, "reference table")


def load_final_evals(run_dirs: Sequence[str | Path]) -> pd.DataFrame:
    """Every run's final_eval.csv, concatenated: one row per (variant, seed, held-out episode)."""
    frames = [read_table(Path(d) / FINAL_EVAL_FILE, FINAL_EVAL_COLUMNS, "final evaluation") for d in run_dirs]
    return pd.concat(frames, ignore_index=True)
