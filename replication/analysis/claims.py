"""The paper's claims (``paper/claims.yaml``) checked against the aggregated runs, each with a verdict.

Each claim reduces every run (seed) to one number (its ``measure``: a window mean, a slope, a change of
spread, the episodes to a return threshold, or a per-run total such as the training FLOPs) and compares the two
variants (or one variant against 0) as a difference of means over seeds with a 95% percentile-bootstrap CI,
plus the probability of the claimed order for a random pair of runs (ties half). The verdict follows
:data:`VERDICT_RULE`, written word for word into ``claims.md``.

The claims file is read by ``claims_file``; ``claims_report`` writes the results as claims.csv and claims.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from replication.analysis import stats
from replication.analysis.by_run import episode_count, per_run, window_means, with_derived
from replication.analysis.claims_file import VARIANTS, Claim, ClaimsFile, scale_window
from replication.analysis.formats import csv_number
from replication.errors import ClaimsError, ReplicationError
from replication.variants import COMPARED, CONTROL, TREATMENT

VERDICTS = ("supported", "not supported", "inconclusive", "not checked")
MIN_SEEDS = 2  # below this no CI is possible and the verdict is inconclusive
FEW_SEEDS = 5  # below this the percentile bootstrap under-covers: verdicts are flagged as provisional
CSV_COLUMNS = [
    "id",
    "where",
    "measure",
    "table",
    "metric",
    "window",
    "episodes",
    "direction",
    *(f"n_seeds_{v}" for v in COMPARED),
    *COMPARED,
    "difference",
    "ci_low",
    "ci_high",
    "prob_claimed_order",
    "prob_ci_low",
    "prob_ci_high",
    "verdict",
    "note",
]

VERDICT_RULE = (
    "For each claim every run (seed) is reduced to one number by the claim's measure. The effect is the "
    "difference of the means over seeds, attention \u2212 baseline (for a claim about one variant: the mean of "
    "its per-seed statistic), with a 95% percentile-bootstrap CI in which the seeds of each variant are "
    "resampled independently. **supported**: the CI lies entirely on the claimed side of 0. "
    "**not supported**: the point estimate is 0 or on the opposite side (marked *contradicted* when the CI "
    "lies entirely on the opposite side). **inconclusive**: the point estimate is on the claimed side but the "
    f"CI includes 0, or a variant has fewer than {MIN_SEEDS} seeds. **not checked**: the data the claim needs "
    "were not given (training compute needs the run directories' provenance.json, `--runs`). "
    "P(claimed order) is the probability that a random run of the variant claimed better beats a random run "
    "of the other (ties count half; for a one-variant claim, the share of seeds whose statistic lies on the "
    "claimed side of 0), with its bootstrap CI. No correction for multiple comparisons is made."
)


# ---------------------------------------------------------------------------------------------- per-seed values
@dataclasses.dataclass
class Data:
    episodes: pd.DataFrame  # with the derived `collision` column
    evals: pd.DataFrame
    provenance: pd.DataFrame | None
    n_episodes: int
    stats_cfg: Mapping
    paper_episodes: int
    threshold_fraction: float


def _frame(data: Data, claim: Claim) -> pd.DataFrame:
    frame = data.episodes if claim.table == "episodes" else data.evals
    if claim.metric not in frame.columns:
        raise ClaimsError(f"claim {claim.id}: metric {claim.metric!r} is not a column of the {claim.table} table")
    return frame


def _windowed(data: Data, claim: Claim, variant: str, first: int, last: int) -> np.ndarray:
    """``variant``'s metric restricted to episodes [first, last], shape (runs, episodes), runs in seed order."""
    frame = _frame(data, claim)
    part = frame[(frame["episode"] >= first) & (frame["episode"] <= last)]
    return per_run(part, variant, claim.metric)[1]


def _threshold(data: Data, claim: Claim, first: int, last: int) -> float:
    """halfway (threshold_fraction) from the pooled first-bin mean to the best pooled bin mean."""
    binned = []
    for variant in VARIANTS:
        values = _windowed(data, claim, variant, first, last)
        binned.append(stats.bin_episodes(values, data.stats_cfg["bin_episodes"])[1])
    pooled = np.concatenate(binned).mean(axis=0)
    lo, hi = float(pooled[0]), float(pooled.max())
    return lo + data.threshold_fraction * (hi - lo)


def seed_values(data: Data, claim: Claim, variant: str, first: int, last: int) -> tuple[np.ndarray, str]:
    """The per-seed statistic of ``claim`` for ``variant`` and a note (empty when there is nothing to say)."""
    if claim.measure == "run_total":
        prov = data.provenance[data.provenance["variant"] == variant]
        if claim.metric not in prov.columns:
            raise ClaimsError(f"claim {claim.id}: metric {claim.metric!r} is not a column of the provenance table")
        return prov[claim.metric].to_numpy(dtype=float), ""
    if claim.measure == "mean":
        _, values = window_means(_frame(data, claim), variant, claim.metric, first, last)
        return values, ""
    values = _windowed(data, claim, variant, first, last)
    episodes = np.arange(first, first + values.shape[1])
    if claim.measure == "slope":
        return stats.slope(values, episodes), ""
    if claim.measure == "std_change":
        ref = scale_window(claim.reference_window, data.paper_episodes, data.n_episodes)
        ref_values = _windowed(data, claim, variant, *ref)
        return values.std(axis=1) - ref_values.std(axis=1), ""
    # episodes_to_threshold
    bin_size = data.stats_cfg["bin_episodes"]
    threshold = _threshold(data, claim, first, last)
    ends, binned = stats.bin_episodes(values, bin_size)
    reached = binned >= threshold
    censored = last + bin_size
    out = np.where(reached.any(axis=1), ends[reached.argmax(axis=1)] + first - 1, censored).astype(float)
    n_censored = int((~reached.any(axis=1)).sum())
    note = f"threshold {csv_number(threshold)}"
    if n_censored:
        note += f"; {n_censored} {variant} run(s) never reached it (counted as {censored})"
    return out, note


# ---------------------------------------------------------------------------------------------- verdicts
def verdict(sign: int, estimate: float, low: float, high: float, n_min: int) -> tuple[str, str]:
    """The verdict of :data:`VERDICT_RULE` and a note."""
    if n_min < MIN_SEEDS:
        return "inconclusive", f"fewer than {MIN_SEEDS} seeds"
    e, lo, hi = sign * estimate, min(sign * low, sign * high), max(sign * low, sign * high)
    if lo > 0:
        return "supported", ""
    if e <= 0:
        if hi < 0:
            return "not supported", "contradicted: the CI lies entirely on the opposite side"
        if e == 0:
            return "not supported", "no difference"
        return "not supported", "the estimate points the opposite way (CI includes 0)"
    return "inconclusive", "the estimate points the claimed way but the CI includes 0"


def _join(*notes: str) -> str:
    return "; ".join(n for n in notes if n)


def _describe_claim(claim: Claim, data: Data, first: int, last: int) -> dict:
    """The columns of a claim's row that say what was checked (id .. direction)."""
    row = {
        "id": claim.id,
        "where": claim.where,
        "measure": claim.measure,
        "table": claim.table,
        "metric": claim.metric,
        "window": f"{claim.window[0]}-{claim.window[1]}",
        "episodes": f"{first}-{last}",
        "direction": claim.direction if not claim.within else f"{claim.variant} {claim.direction}",
    }
    if claim.measure == "std_change":
        ref = scale_window(claim.reference_window, data.paper_episodes, data.n_episodes)
        row["episodes"] += f" vs {ref[0]}-{ref[1]}"
    return row


def _effect(claim: Claim, values: Mapping[str, np.ndarray], stats_cfg: Mapping) -> tuple[float, ...]:
    """(difference, its CI, P(claimed order), its CI) for a claim's per-seed values."""
    samples, seed = stats_cfg["bootstrap_samples"], stats_cfg["seed"]
    if claim.within:
        x = values[claim.variant]
        zero = np.zeros(1)
        diff, low, high = stats.mean_ci(x, samples, seed)
        pair = (x, zero) if claim.sign > 0 else (zero, x)
    else:
        a, b = values[TREATMENT], values[CONTROL]
        diff, low, high = stats.mean_difference_ci(a, b, samples, seed)
        pair = (a, b) if claim.sign > 0 else (b, a)
    p, p_low, p_high = stats.probability_of_improvement_ci(*pair, samples, seed)
    return tuple(float(v) for v in (diff, low, high, p, p_low, p_high))


def check_claim(claim: Claim, data: Data) -> dict:
    first, last = scale_window(claim.window, data.paper_episodes, data.n_episodes)
    row = _describe_claim(claim, data, first, last)
    empty = dict.fromkeys(CSV_COLUMNS[8:18], math.nan)
    if claim.table == "provenance" and data.provenance is None:
        return {
            **row,
            **empty,
            "verdict": "not checked",
            "note": "needs the run directories' provenance.json: pass --runs",
        }
    notes = []
    try:
        values = {}
        for variant in [claim.variant] if claim.within else VARIANTS:
            values[variant], note = seed_values(data, claim, variant, first, last)
            notes.append(note)
    except (ValueError, ReplicationError) as exc:  # too short a window for a slope, a variant missing, ...
        return {**row, **empty, "verdict": "inconclusive", "note": f"cannot be measured: {exc}"}
    notes = list(dict.fromkeys(notes))  # one threshold note, not one per variant
    out = {**row, **empty}
    for variant, x in values.items():
        out[f"n_seeds_{variant}"] = len(x)
        out[variant] = float(x.mean()) if len(x) else math.nan
    n_min = min(len(x) for x in values.values())
    if n_min == 0:
        return {**out, "verdict": "inconclusive", "note": _join(*notes, "no runs")}
    diff, low, high, p, p_low, p_high = _effect(claim, values, data.stats_cfg)
    label, note = verdict(claim.sign, diff, low, high, n_min)
    if label != "not checked" and n_min < FEW_SEEDS and n_min >= MIN_SEEDS:
        notes.append(f"only {n_min} seeds: provisional")
    out.update(
        difference=diff,
        ci_low=low,
        ci_high=high,
        prob_claimed_order=p,
        prob_ci_low=p_low,
        prob_ci_high=p_high,
        verdict=label,
        note=_join(note, *notes),
    )
    return out


def check(
    claims_file: ClaimsFile,
    episodes: pd.DataFrame,
    evals: pd.DataFrame,
    stats_cfg: Mapping,
    provenance: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """One row per claim, CSV_COLUMNS, in the order of the claims file."""
    data = Data(
        episodes=with_derived(episodes),
        evals=evals,
        provenance=provenance,
        n_episodes=episode_count(episodes),
        stats_cfg=stats_cfg,
        paper_episodes=claims_file.paper_episodes,
        threshold_fraction=claims_file.threshold_fraction,
    )
    rows = [check_claim(claim, data) for claim in claims_file.claims]
    frame = pd.DataFrame(rows, columns=CSV_COLUMNS)
    for column in (f"n_seeds_{v}" for v in COMPARED):
        frame[column] = frame[column].astype("Int64")
    return frame


def seeds_per_variant(episodes: pd.DataFrame, order: Sequence[str] = VARIANTS) -> dict[str, int]:
    counts = episodes.groupby("variant")["seed"].nunique()
    return {v: int(counts[v]) for v in [*order, *sorted(set(counts.index) - set(order))] if v in counts.index}
