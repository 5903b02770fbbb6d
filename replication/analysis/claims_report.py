"""claims.csv and claims.md: the checked claims as a table, and as a report with the verdict rule, the windows and
how each claim is measured."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from replication.analysis.claims import VERDICT_RULE, VERDICTS
from replication.analysis.claims_file import VARIANTS, Claim, ClaimsFile
from replication.analysis.formats import (
    DASH,
    csv_text,
    format_count,
    format_number,
    format_number_ci,
    format_points_ci,
    format_rate,
    format_share_ci,
    is_rate,
)
from replication.variants import COMPARED


def to_csv(results: pd.DataFrame) -> str:
    return csv_text(results)


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _seeds(row) -> str:
    parts = [str(row[f"n_seeds_{v}"]) for v in VARIANTS if not pd.isna(row[f"n_seeds_{v}"])]
    return "/".join(parts) if parts else "\u2014"


def claim_formatters(measure: str, metric: str):
    """How a claim's per-variant values and its effect [CI] print: rates as percentages (effects in points),
    episodes to a threshold as whole episodes, anything else (a run's GFLOP among them) as a quantity."""
    if measure == "episodes_to_threshold":
        return format_count, lambda d, lo, hi: format_number_ci(d, lo, hi, signed=True, decimals=0)
    if measure == "mean" and is_rate(metric):
        return format_rate, format_points_ci
    return format_number, lambda d, lo, hi: format_number_ci(d, lo, hi, signed=True)


def _results_row(row: Mapping, claim: Claim) -> str:
    """One line of the markdown results table."""
    value, effect_of = claim_formatters(row["measure"], row["metric"])
    if pd.isna(row["difference"]):
        effect, prob = DASH, DASH
    else:
        effect = effect_of(row["difference"], row["ci_low"], row["ci_high"])
        prob = format_share_ci(row["prob_claimed_order"], row["prob_ci_low"], row["prob_ci_high"])
    cells = (
        row["id"],
        f"{claim.text} ({row['direction']})",
        row["where"],
        f"{row['measure']} ({row['table']}.{row['metric']})",
        f"{row['window']} \u2192 {row['episodes']}",
        *(value(row[v]) for v in COMPARED),
        effect,
        prob,
        _seeds(row),
        f"**{row['verdict']}**",
    )
    return "| " + " | ".join(_cell(c) for c in cells) + " |"


def to_markdown(
    claims_file: ClaimsFile,
    results: pd.DataFrame,
    stats_cfg: Mapping,
    n_episodes: int,
    seeds: Mapping[str, int],
    heldout: str | None = None,
) -> str:
    """claims.md; ``heldout`` (``analysis.heldout.sentence``) says, in the header, whether the learners learned."""
    counts = results["verdict"].value_counts()
    summary = ", ".join(f"{int(counts.get(v, 0))} {v}" for v in VERDICTS if counts.get(v, 0))
    by_id = {c.id: c for c in claims_file.claims}
    runs = ", ".join(f"{v}: {n} seeds" for v, n in seeds.items())
    lines = [
        "# The paper's claims, checked",
        "",
        f"Runs of {n_episodes} training episodes ({runs}); {stats_cfg['bootstrap_samples']} bootstrap resamples, "
        f"seed {stats_cfg['seed']}. {len(results)} claims: {summary}.",
        "",
        *([heldout, ""] if heldout else []),
        "## Verdict rule",
        "",
        VERDICT_RULE,
        "",
        "## Windows",
        "",
        f"Claim windows are written in paper episodes (1\u2013{claims_file.paper_episodes}) and scaled to the "
        f"runs' {n_episodes} episodes: paper episodes [a, b] become run episodes "
        f"floor((a \u2212 1)\u00b7n/{claims_file.paper_episodes} + \u00bd) + 1 to "
        f"floor(b\u00b7n/{claims_file.paper_episodes} + \u00bd). The column *episodes* shows the run episodes used. "
        f"Convergence (episodes_to_threshold): each run's return in bins of {stats_cfg['bin_episodes']} episodes; "
        f"the threshold is {claims_file.threshold_fraction:g} of the way from the pooled (all runs of "
        "both variants) first-bin mean to the best pooled bin mean; a run's value is the last episode of its first "
        "bin at or above the threshold.",
        "",
        "## Results",
        "",
        "| id | claim | where | measure (metric) | paper window \u2192 episodes | attention | baseline "
        "| effect [95% CI] | P(claimed order) [95% CI] | seeds | verdict |",
        "|---|---|---|---|---|---:|---:|---:|---:|---:|---|",
    ]
    lines += [_results_row(row, by_id[row["id"]]) for row in results.to_dict("records")]
    lines += ["", "## How each claim is measured", ""]
    for row in results.to_dict("records"):
        claim = by_id[row["id"]]
        note = f" Note: {row['note']}." if isinstance(row["note"], str) and row["note"] else ""
        lines.append(f"- **{claim.id}** ({row['verdict']}): {claim.how}{note}")
    lines.append("")
    return "\n".join(lines)
