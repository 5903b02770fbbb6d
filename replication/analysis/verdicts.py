"""Verdicts across regimes: each claim's effect, CI and verdict in every regime side by side.

A regime is a committed figures folder of one configuration (e.g. the literal config with 5 and with 10 seeds,
a configuration in which SAC learns). Its ``claims.csv`` gives the verdicts, its ``table1_results.csv`` each
variant's final held-out success (the ``heldout_success_rate`` rows); the first row puts those beside the
reference controllers' success on the same held-out set (the regime's own ``reference.csv``: the imitation
reference differs per configuration) and, where the peer table has rows of the regime's configuration, beside
the peer learners' held-out success.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from replication.analysis.claims_report import claim_formatters
from replication.analysis.formats import DASH, csv_number, csv_text, format_rate, format_rate_ci
from replication.analysis.heldout import HELDOUT_METRIC
from replication.departures import regime_name
from replication.errors import RunFileError

SUCCESS_ROW = "heldout_success"
# verdicts.csv: effect = attention - baseline (or the trend) with its CI; prob_* = the probability that the claimed
# order holds (claims.csv's probability of improvement, read the claimed way) with its CI: the forest plot's axis.
COLUMNS = [
    "claim",
    "regime",
    "effect",
    "ci_low",
    "ci_high",
    "verdict",
    "n_seeds",
    "prob_claimed",
    "prob_low",
    "prob_high",
]
# A regime's tables: claims.csv, table1_results.csv, reference.csv and its configuration's rows of peer.csv.
Regime = tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame, pd.DataFrame]
REFERENCE_POLICIES = ("scripted", "imitation", "straight")
CELL = "cell"  # a column of the long table that only the markdown prints (the effect as a reader reads it)
MOVED_MARK = "*"  # after a verdict that moved in a replicate: the README's matrix and the forest plot


def success_cell(regime: str, table: pd.DataFrame) -> dict:
    """Each variant's final held-out success (mean, CI low, CI high over seeds) from a table1_results.csv."""
    rows = table[table["metric"] == HELDOUT_METRIC].set_index("variant")
    if rows.empty:
        raise RunFileError(
            f"regime {regime}: its table1_results.csv has no {HELDOUT_METRIC} rows, expected a table written with"
            " --runs and --reference (the DAG's table rule)"
        )
    return {
        v: (float(rows.loc[v, "mean"]), float(rows.loc[v, "ci_low"]), float(rows.loc[v, "ci_high"])) for v in rows.index
    }


def _success_text(success: dict, refs: pd.Series, peers: pd.DataFrame, rate=csv_number, rate_ci=None) -> str:
    """The success row: each variant's, each reference's and each peer's held-out success; for the CSV by default,
    for the markdown with ``rate`` and ``rate_ci`` (percentages)."""
    rate_ci = rate_ci or (lambda m, lo, hi: f"{rate(m)} [{rate(lo)}, {rate(hi)}]")
    trained = " ".join(f"{v}={rate_ci(m, lo, hi)}" for v, (m, lo, hi) in success.items())
    text = trained + "; " + " ".join(f"{p}={rate(float(refs[p]))}" for p in REFERENCE_POLICIES if p in refs)
    if not peers.empty:
        text += "; peers " + " ".join(
            f"{r.learner}={rate_ci(r.heldout_success, r.heldout_success_low, r.heldout_success_high)}"
            for r in peers.itertuples()
        )
    return text


def matrix(regimes: Mapping[str, Regime]) -> pd.DataFrame:
    """Long table: one row per (claim, regime) with effect, CI, verdict and seeds; the success row first."""
    rows = []
    for regime, (claims, table, references, peers) in regimes.items():
        refs = references.set_index("policy")["success_rate"]
        success = success_cell(regime, table)
        nan = (float("nan"),) * 3
        rows.append(
            {
                "claim": SUCCESS_ROW,
                "regime": regime,
                "effect": success.get("attention", nan)[0] - success.get("baseline", nan)[0],
                "ci_low": float("nan"),
                "ci_high": float("nan"),
                "verdict": _success_text(success, refs, peers),
                "n_seeds": int(table["n_seeds"].max()),
                CELL: _success_text(success, refs, peers, format_rate, format_rate_ci),
            }
        )
        for c in claims.itertuples():
            effect_of = claim_formatters(c.measure, c.metric)[1]
            rows.append(
                {
                    "claim": c.id,
                    "regime": regime,
                    "effect": float(c.difference),
                    "ci_low": float(c.ci_low),
                    "ci_high": float(c.ci_high),
                    "verdict": c.verdict,
                    "n_seeds": int(pd.Series([c.n_seeds_attention, c.n_seeds_baseline]).min()),  # one-variant claims
                    "prob_claimed": float(c.prob_claimed_order),
                    "prob_low": float(c.prob_ci_low),
                    "prob_high": float(c.prob_ci_high),
                    CELL: effect_of(float(c.difference), float(c.ci_low), float(c.ci_high)),
                }
            )
    return pd.DataFrame(rows, columns=[*COLUMNS, CELL])


def with_replicates(long: pd.DataFrame, replicates: Mapping[str, list[pd.DataFrame]]) -> pd.DataFrame:
    """``long`` with ``replicates`` (how many), ``replicate_verdicts`` (theirs, "; "-joined) and ``held`` (yes / no;
    empty where a row has none) where some regime has replicates ({regime: [claims.csv, ...]}); else ``long`` as is.

    A verdict *held* when every replicate's claims.csv gives the regime's claim the same verdict: a 5-seed verdict
    that moves when the same seeds run on another CPU, or when other seeds run, was never firm.
    """
    if not any(replicates.values()):
        return long
    by_id = {regime: [c.set_index("id")["verdict"] for c in tables] for regime, tables in replicates.items()}
    counts, words, held = [], [], []
    for r in long.itertuples():
        found = [v.get(r.claim) for v in by_id.get(r.regime, [])] if r.claim != SUCCESS_ROW else []
        complete = bool(found) and None not in found
        counts.append(len(found))
        words.append("; ".join(found) if complete else "")
        held.append(("yes" if all(v == r.verdict for v in found) else "no") if complete else "")
    return long.assign(replicates=counts, replicate_verdicts=words, held=held)


def moved(long: pd.DataFrame) -> pd.Series:
    """Per row: its verdict moved in a replicate (``held`` is no); all False without replicates."""
    if "held" not in long:
        return pd.Series(False, index=long.index)
    return long["held"].fillna("").eq("no")


def held_counts(long: pd.DataFrame) -> tuple[int, int]:
    """(held, moved): the verdicts with replicates that held in every one, and those that moved in some."""
    if "held" not in long:
        return 0, 0
    return int(long["held"].eq("yes").sum()), int(moved(long).sum())


def to_csv(long: pd.DataFrame) -> str:
    return csv_text(long.drop(columns=[CELL], errors="ignore"))


def read(path) -> pd.DataFrame:
    """verdicts.csv back (the forest plot's source data); RunFileError naming the file if a column is missing."""
    long = pd.read_csv(path)
    missing = [c for c in COLUMNS if c not in long]
    if missing:
        raise RunFileError(f"{path}: not a verdicts table (missing column(s) {', '.join(missing)})")
    return long


def to_markdown(long: pd.DataFrame) -> str:
    """One row per claim, one column per regime: effect [95% CI] and verdict."""
    regimes = list(dict.fromkeys(long["regime"]))
    claims = list(dict.fromkeys(long["claim"]))
    cell = {(r.claim, r.regime): r for r in long.itertuples()}
    lines = [
        "# Verdicts across regimes",
        "",
        "Each claim of paper/claims.yaml in every regime: attention − baseline [95% CI], verdict (n seeds). The "
        "first row is each regime's final held-out success per variant, mean [95% CI] over seeds, beside the "
        f"{', '.join(REFERENCE_POLICIES)} references' success on the same held-out set and, where run, the peer "
        "learners' (stable-baselines3's SAC, figures/peer.csv).",
        "",
        *_replicate_lines(long),
        "| claim | " + " | ".join(regimes) + " |",
        "|---|" + "---|" * len(regimes),
    ]
    for claim in claims:
        cells = []
        for regime in regimes:
            r = cell.get((claim, regime))
            if r is None:
                cells.append("—")
            elif claim == SUCCESS_ROW:
                cells.append(f"{getattr(r, CELL)} (n={r.n_seeds})")
            else:
                cells.append(f"{getattr(r, CELL)} **{r.verdict}** (n={r.n_seeds}{_held_text(r)})")
        lines.append(f"| {claim} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _held_text(r) -> str:
    """A cell's replicate note: ``; held 2/2`` or ``; moved: inconclusive in 1 of 2``; empty without replicates."""
    if getattr(r, "held", "") not in ("yes", "no"):  # no replicate (empty, or NaN read back from verdicts.csv)
        return ""
    if r.held == "yes":
        return f"; held {r.replicates}/{r.replicates}"
    moved = [v for v in r.replicate_verdicts.split("; ") if v != r.verdict]
    return f"; moved: {', '.join(dict.fromkeys(moved))} in {len(moved)} of {r.replicates}"


def _replicate_lines(long: pd.DataFrame) -> list[str]:
    """The paragraph saying which regimes have replicates and how many of their verdicts held."""
    held, moved = held_counts(long)
    if not held + moved:
        return []
    with_replicates = sorted({r.regime for r in long.itertuples() if r.held}, key=list(long["regime"]).index)
    return [
        f"Replicates: {', '.join(with_replicates)} were also run again (the same configuration and seeds on "
        f"another CPU, or the same configuration on other seeds; config.yaml `regimes[].replicates`). Of "
        f"their {held + moved} verdicts, **{held} held** in "
        f"every replicate and **{moved} moved** (marked *moved*: read those as not firm).",
        "",
    ]


def to_glance_markdown(long: pd.DataFrame, success: Mapping[str, Mapping[str, tuple[float, float, float]]]) -> str:
    """The README's answer at a glance: per regime, each critic's final held-out success [95% CI] ({regime name:
    {variant: (mean, low, high)}}, ``success_cell`` of its table1_results.csv) and its claims counted by verdict,
    with how many held in every replicate where it has replicates."""
    lines = [
        "| regime | held-out success, attention | baseline | claims: supported / not / inconclusive "
        "| held in its replicates |",
        "|---|---:|---:|---:|---:|",
    ]
    for regime in dict.fromkeys(long["regime"]):
        cell = success[regime_name(regime)]
        rows = long[(long["regime"] == regime) & (long["claim"] != SUCCESS_ROW)]
        counts = " / ".join(
            str(int((rows["verdict"] == v).sum())) for v in ("supported", "not supported", "inconclusive")
        )
        held, moved_ = held_counts(rows)
        replicated = f"{held} of {held + moved_}" if held + moved_ else DASH
        rates = [format_rate_ci(*cell[v]) if v in cell else DASH for v in ("attention", "baseline")]
        lines.append(f"| {regime} | {rates[0]} | {rates[1]} | {counts} | {replicated} |")
    return "\n".join(lines) + "\n"


def to_compact_markdown(long: pd.DataFrame) -> str:
    """One row per claim, one column per regime, the verdict word only (MOVED_MARK where it moved in a replicate): the
    README's matrix at a glance."""
    regimes = list(dict.fromkeys(long["regime"]))
    cell = {
        (r.claim, r.regime): r.verdict + (MOVED_MARK if m else "")
        for r, m in zip(long.itertuples(), moved(long), strict=True)
        if r.claim != SUCCESS_ROW
    }
    lines = ["| claim | " + " | ".join(regimes) + " |", "|---|" + "---|" * len(regimes)]
    for claim in dict.fromkeys(c for c, _ in cell):
        lines.append(f"| {claim} | " + " | ".join(cell.get((claim, r), "—") for r in regimes) + " |")
    return "\n".join(lines) + "\n"
