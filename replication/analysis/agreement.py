"""Does a rerun agree with the committed results where the bytes cannot match (another CPU, OS or wheel)?

Per figures folder (a regime), each metric of table1_results.csv is a mean over n seeds with a 95% percentile
bootstrap CI in both the committed table and the rerun's. Their difference is judged against the two-sample
interval built from both CIs: each standard error is read back as CI width / (2 x 1.96), times sqrt(n / (n - 1))
because the bootstrap of a mean divides by n, and the interval takes Student's t with n_c + n_r - 2 degrees of
freedom (five seeds are few). With many metrics a few fall outside a 95% interval by chance alone, so a metric
*disagrees* only beyond the Bonferroni-adjusted interval of the whole comparison.
The deterministic references (random, straight, scripted) must match to a relative 1e-6; the verdicts of
claims.csv are listed where they differ. One line says whether the reproduction agrees within noise.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd
from scipy import stats

from replication.analysis.formats import format_number, format_number_ci, format_points, format_rate_ci, is_rate

Z95 = stats.norm.ppf(0.975)
FAMILY_ALPHA = 0.05  # the chance, over all metrics of a comparison, of calling one that agrees a disagreement
DETERMINISTIC = ("random", "straight", "scripted")  # reference policies with no training: same numbers up to ulps
REFERENCE_RTOL = 1e-6
METRIC_COLUMNS = [
    "folder",
    "variant",
    "metric",
    "committed",
    "committed_ci",
    "rerun",
    "rerun_ci",
    "difference",
    "z",
    "df",
    "within_committed_ci",
    "agrees",
]


def _standard_error(low: float, high: float, n: int) -> float:
    """The standard error of a mean over ``n`` seeds from its percentile bootstrap CI (bootstrap's 1/n undone)."""
    if not all(map(math.isfinite, (low, high))) or n < 2:
        return math.nan
    return (high - low) / (2 * Z95) * math.sqrt(n / (n - 1))


def metric_rows(folder: str, committed: pd.DataFrame, rerun: pd.DataFrame) -> pd.DataFrame:
    """One row per (variant, metric) in both tables: both means and CIs, the difference and its z."""
    keys = ["variant", "metric"]
    both = committed.merge(rerun, on=keys, suffixes=("_c", "_r"))
    rows = []
    for r in both.itertuples():
        se = math.hypot(
            _standard_error(r.ci_low_c, r.ci_high_c, r.n_seeds_c), _standard_error(r.ci_low_r, r.ci_high_r, r.n_seeds_r)
        )
        difference = r.mean_r - r.mean_c
        z = difference / se if se > 0 else (0.0 if difference == 0 else math.inf)
        rows.append(
            {
                "folder": folder,
                "variant": r.variant,
                "metric": r.metric,
                "committed": r.mean_c,
                "committed_ci": (r.ci_low_c, r.ci_high_c),
                "rerun": r.mean_r,
                "rerun_ci": (r.ci_low_r, r.ci_high_r),
                "difference": difference,
                "z": z,
                "df": int(r.n_seeds_c + r.n_seeds_r - 2),
                "within_committed_ci": bool(r.ci_low_c <= r.mean_r <= r.ci_high_c),
            }
        )
    return pd.DataFrame(rows, columns=METRIC_COLUMNS[:-1])


def with_agreement(metrics: pd.DataFrame) -> pd.DataFrame:
    """``metrics`` with ``agrees``: |t| within the Bonferroni-adjusted two-sample interval of all its rows."""
    n = len(metrics)
    pairs = zip(metrics["z"], metrics["df"], strict=True)
    return metrics.assign(agrees=[bool(abs(z) <= family_t(n, df)) for z, df in pairs])


def family_t(n_metrics: int, df: int) -> float:
    """The |t| beyond which one of ``n_metrics`` compared means disagrees (Bonferroni at FAMILY_ALPHA, Student t)."""
    return float(stats.t.ppf(1 - FAMILY_ALPHA / (2 * max(n_metrics, 1)), max(df, 1)))


REFERENCE_COLUMNS = ["folder", "policy", "column", "committed", "rerun"]
VERDICT_COLUMNS = ["folder", "claim", "committed", "rerun"]


def reference_rows(folder: str, committed: pd.DataFrame, rerun: pd.DataFrame) -> pd.DataFrame:
    """The deterministic reference policies whose rates or returns differ beyond REFERENCE_RTOL."""
    both = committed.merge(rerun, on="policy", suffixes=("_c", "_r"))
    rows = []
    for r in both[both["policy"].isin(DETERMINISTIC)].itertuples():
        for column in ("success_rate", "collision_rate", "mean_return", "mean_steps"):
            old, new = getattr(r, f"{column}_c"), getattr(r, f"{column}_r")
            if not math.isclose(old, new, rel_tol=REFERENCE_RTOL, abs_tol=1e-12):
                rows.append({"folder": folder, "policy": r.policy, "column": column, "committed": old, "rerun": new})
    return pd.DataFrame(rows, columns=REFERENCE_COLUMNS)


def verdict_rows(folder: str, committed: pd.DataFrame, rerun: pd.DataFrame) -> pd.DataFrame:
    """Every claim whose verdict differs between the committed claims.csv and the rerun's."""
    both = committed[["id", "verdict"]].merge(rerun[["id", "verdict"]], on="id", suffixes=("_c", "_r"))
    moved = both[both["verdict_c"] != both["verdict_r"]]
    return pd.DataFrame(
        {"folder": folder, "claim": moved["id"], "committed": moved["verdict_c"], "rerun": moved["verdict_r"]},
        columns=VERDICT_COLUMNS,
    ).reset_index(drop=True)


def summary_line(metrics: pd.DataFrame, references: pd.DataFrame, verdicts: pd.DataFrame, n_claims: int) -> str:
    """The one-line answer: does the rerun agree with the committed results within noise?"""
    outside = int((~metrics["within_committed_ci"]).sum())
    disagree = metrics[~metrics["agrees"]]
    counts = (
        f"{len(metrics) - len(disagree)} of {len(metrics)} metric means within noise (|t| <= "
        f"{family_t(len(metrics), int(metrics['df'].max())):.2f}; {outside} outside the committed 95% CI), "
        f"{len(verdicts)} of {n_claims} verdicts differ"
    )
    if disagree.empty and references.empty:
        return f"AGREES within noise: {counts}."
    worst = disagree.reindex(disagree["z"].abs().sort_values(ascending=False).index).head(3)
    named = [f"{r.folder}/{r.variant}/{r.metric} (t = {r.z:+.1f})" for r in worst.itertuples()]
    named += [f"reference {r.folder}/{r.policy}/{r.column}" for r in references.head(3).itertuples()]
    return f"DOES NOT AGREE: {counts}; beyond noise: {', '.join(named)}."


def to_markdown(
    metrics: pd.DataFrame, references: pd.DataFrame, verdicts: pd.DataFrame, line: str, sources: Mapping[str, str]
) -> str:
    """The agreement report: the answer, the verdicts that differ, the metrics beyond noise, then every metric."""

    def with_ci(metric: str, mean: float, pair) -> str:
        return (format_rate_ci if is_rate(metric) else format_number_ci)(mean, *pair)

    def difference(metric: str, d: float) -> str:
        return format_points(d) if is_rate(metric) else format_number(d, signed=True)

    lines = [
        "# Agreement of a rerun with the committed results",
        "",
        f"Committed: {sources['committed']}; rerun: {sources['rerun']}.",
        "",
        f"**{line}**",
        "",
        "## Verdicts that differ",
        "",
    ]
    if verdicts.empty:
        lines.append("None.")
    else:
        lines += ["| folder | claim | committed | rerun |", "|---|---|---|---|"]
        lines += [f"| {r.folder} | `{r.claim}` | {r.committed} | {r.rerun} |" for r in verdicts.itertuples()]
    lines += ["", "## Deterministic references that differ", ""]
    if references.empty:
        lines.append(f"None (random, straight and scripted match to a relative {REFERENCE_RTOL:g}).")
    else:
        lines += ["| folder | policy | column | committed | rerun |", "|---|---|---|---|---|"]
        lines += [
            f"| {r.folder} | {r.policy} | {r.column} | {r.committed:.10g} | {r.rerun:.10g} |"
            for r in references.itertuples()
        ]
    lines += [
        "",
        "## Every metric",
        "",
        "Mean over seeds [95% bootstrap CI]; t: the difference over its two-sample standard error.",
        "",
        "| folder | variant | metric | committed | rerun | difference | t | within noise |",
        "|---|---|---|---|---|---:|---:|---|",
    ]
    lines += [
        f"| {r.folder} | {r.variant} | {r.metric} | {with_ci(r.metric, r.committed, r.committed_ci)} | "
        f"{with_ci(r.metric, r.rerun, r.rerun_ci)} | {difference(r.metric, r.difference)} | {r.z:+.2f} | "
        f"{'yes' if r.agrees else '**no**'} |"
        for r in metrics.itertuples()
    ]
    return "\n".join(lines) + "\n"
