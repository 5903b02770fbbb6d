"""The aggregated tables run by run: the variants present, the common episode count, one variant's column as a
(runs, episodes) array in seed order, and per-run means over an episode window; what the table, the claims, the
curves and the screening reduce each run with."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from replication.contracts import COLLISIONS
from replication.errors import RunFileError


def variants_in(frame: pd.DataFrame, order: Sequence[str] = ()) -> list[str]:
    """The variants present in ``frame``: those of ``order`` first, in that order, then the rest sorted."""
    present = set(frame["variant"].unique())
    return [v for v in order if v in present] + sorted(present - set(order))


def episode_count(episodes: pd.DataFrame) -> int:
    """The number of training episodes every run has; raise if the runs differ in length."""
    counts = episodes.groupby(["variant", "seed"])["episode"].max()
    if counts.nunique() != 1:
        detail = ", ".join(f"{v}/seed{s}: {n}" for (v, s), n in counts.items())
        raise RunFileError(f"runs of different lengths cannot be compared episode by episode ({detail})")
    return int(counts.iloc[0])


def per_run(frame: pd.DataFrame, variant: str, column: str) -> tuple[list[int], np.ndarray]:
    """One variant's ``column`` as an array of shape (runs, episodes), runs in seed order, with their seeds.

    ``frame`` is an aggregated episodes table (every run holds episodes 1..n) or a subset of one.
    """
    part = frame[frame["variant"] == variant]
    if part.empty:
        raise RunFileError(f"no runs of variant {variant!r} (found {', '.join(variants_in(frame))})")
    present = part.pivot(index="seed", columns="episode", values="episode")
    if present.isna().any().any():
        raise RunFileError(f"variant {variant!r}: its runs do not all hold the same episodes")
    wide = part.pivot(index="seed", columns="episode", values=column).sort_index()
    return [int(s) for s in wide.index], wide.to_numpy(dtype=float)


def with_derived(episodes: pd.DataFrame) -> pd.DataFrame:
    """The episodes table plus ``collision`` (1 when the episode ended in any collision, else 0)."""
    out = episodes.copy()
    out["collision"] = out["outcome"].isin(COLLISIONS).astype("int64")
    return out


def window_means(frame: pd.DataFrame, variant: str, column: str, first: int, last: int) -> tuple[list[int], np.ndarray]:
    """Per run of ``variant``, the mean of ``column`` over rows with ``first <= episode <= last``: (seeds, (runs,)).

    Works on the episodes and the eval table alike; a run with no row in the window is an error.
    """
    part = frame[frame["variant"] == variant]
    if part.empty:
        raise RunFileError(f"no runs of variant {variant!r} (found {', '.join(variants_in(frame))})")
    seeds = sorted(int(s) for s in part["seed"].unique())
    inside = part[(part["episode"] >= first) & (part["episode"] <= last)]
    means = inside.groupby("seed")[column].mean()
    empty = [s for s in seeds if s not in means.index]
    if empty:
        raise RunFileError(
            f"variant {variant!r}: seed(s) {', '.join(map(str, empty))} have no row in episodes {first}-{last}"
        )
    return seeds, means.loc[seeds].to_numpy(dtype=float)
