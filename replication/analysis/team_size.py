"""The team-size study: held-out success, collisions, steps and cost per team size N and critic, the attention
effect (attention - baseline) per N with its CI, and the verdict on "the advantage grows with N".

Per (N, variant), over seeds: held-out success (final_eval.csv: the final deterministic policy on the held-out
set at that N) with its 95% bootstrap CI, obstacle and UAV-UAV collision rates, mean steps, training GFLOP and
wall seconds (provenance.json). The growth verdict reads the least-squares slope of the effect against N with a
bootstrap CI in which the seeds of every (N, variant) are resampled independently, by the claims' rule
(``analysis.claims.VERDICT_RULE``).
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from replication.analysis import curves, heldout, stats
from replication.analysis.formats import (
    csv_text,
    format_count,
    format_number,
    format_points_ci,
    format_rate,
    format_rate_ci,
)
from replication.outputs import FIGURE_RC
from replication.variants import CONTROL, TREATMENT

COLUMNS = [
    "n_uavs",
    "variant",
    "n_seeds",
    "heldout_success",
    "heldout_success_ci_low",
    "heldout_success_ci_high",
    "uav_collision_rate",
    "obstacle_collision_rate",
    "steps",
    "train_gflop",
    "wall_seconds",
]
EFFECT_COLUMNS = ["n_uavs", "effect", "ci_low", "ci_high", "n_seeds_attention", "n_seeds_baseline"]
GROWTH_CLAIM = "the attention critic's advantage in held-out success grows with the team size N"
VARIANT_STYLES = {  # the colours of the learning curves (analysis.curves.STYLES)
    TREATMENT: {"color": curves.STYLES[TREATMENT]["color"], "marker": "o"},
    CONTROL: {"color": curves.STYLES[CONTROL]["color"], "marker": "s"},
}


def per_seed(finals: pd.DataFrame, provenance: pd.DataFrame) -> pd.DataFrame:
    """One row per (variant, seed) of one team: held-out rates with the collisions split, steps and cost."""
    seeds = heldout.per_seed(finals)
    split = (
        finals.assign(obstacle=finals["outcome"] == "collision_obstacle", uav=finals["outcome"] == "collision_uav")
        .groupby(["variant", "seed"], sort=True)[["obstacle", "uav"]]
        .mean()
    )
    cost = provenance.set_index(["variant", "seed"])[["train_gflop", "wall_seconds"]]
    return seeds.join(split, on=["variant", "seed"]).join(cost, on=["variant", "seed"])


def summary(teams: Mapping[int, pd.DataFrame], stats_cfg: Mapping) -> pd.DataFrame:
    """summary.csv: one row per (N, variant), N ascending, the variants in the registry's order."""
    rows = []
    for n in sorted(teams):
        seeds = teams[n]
        for variant in (TREATMENT, CONTROL):
            part = seeds[seeds["variant"] == variant]
            if part.empty:
                continue
            success = part["success_rate"].to_numpy(dtype=float)
            mean, low, high = stats.mean_ci(success, stats_cfg["bootstrap_samples"], stats_cfg["seed"])
            rows.append(
                {
                    "n_uavs": n,
                    "variant": variant,
                    "n_seeds": len(part),
                    "heldout_success": float(mean),
                    "heldout_success_ci_low": float(low),
                    "heldout_success_ci_high": float(high),
                    "uav_collision_rate": float(part["uav"].mean()),
                    "obstacle_collision_rate": float(part["obstacle"].mean()),
                    "steps": float(part["mean_steps"].mean()),
                    "train_gflop": float(part["train_gflop"].mean()),
                    "wall_seconds": float(part["wall_seconds"].mean()),
                }
            )
    return pd.DataFrame(rows, columns=COLUMNS)


def _success(seeds: pd.DataFrame, variant: str) -> np.ndarray:
    return seeds.loc[seeds["variant"] == variant, "success_rate"].to_numpy(dtype=float)


def effects(teams: Mapping[int, pd.DataFrame], stats_cfg: Mapping) -> pd.DataFrame:
    """attention - baseline held-out success per N, with its CI (the seeds of each critic resampled apart)."""
    rows = []
    for n in sorted(teams):
        x, y = _success(teams[n], TREATMENT), _success(teams[n], CONTROL)
        if not len(x) or not len(y):  # one critic only: no effect to state
            continue
        effect, low, high = stats.mean_difference_ci(x, y, stats_cfg["bootstrap_samples"], stats_cfg["seed"])
        rows.append(
            {"n_uavs": n, "effect": float(effect), "ci_low": float(low), "ci_high": float(high)}
            | {"n_seeds_attention": len(x), "n_seeds_baseline": len(y)}
        )
    return pd.DataFrame(rows, columns=EFFECT_COLUMNS)


def growth(teams: Mapping[int, pd.DataFrame], stats_cfg: Mapping) -> dict:
    """The slope of the effect against N (per UAV) and its bootstrap CI, with the verdict by the claims' rule."""
    sizes = np.array(sorted(teams), dtype=float)
    groups = [(_success(teams[n], TREATMENT), _success(teams[n], CONTROL)) for n in sorted(teams)]
    if len(sizes) < 2 or min(min(len(x), len(y)) for x, y in groups) < 2:  # no slope, or no CI: the claims' rule
        return {"slope": np.nan, "ci_low": np.nan, "ci_high": np.nan, "verdict": "inconclusive", "contradicted": False}

    def slope(effect: np.ndarray) -> float:
        return float(np.polyfit(sizes, effect, 1)[0])

    point = slope(np.array([x.mean() - y.mean() for x, y in groups]))
    rng = np.random.default_rng(stats_cfg["seed"])
    boot = []
    for _ in range(stats_cfg["bootstrap_samples"]):
        effect = [
            x[rng.integers(0, len(x), len(x))].mean() - y[rng.integers(0, len(y), len(y))].mean() for x, y in groups
        ]
        boot.append(slope(np.array(effect)))
    low, high = np.percentile(boot, [2.5, 97.5])
    verdict = ("supported" if low > 0 else "inconclusive") if point > 0 else "not supported"
    contradicted = verdict == "not supported" and high < 0
    return {
        "slope": point,
        "ci_low": float(low),
        "ci_high": float(high),
        "verdict": verdict,
        "contradicted": contradicted,
    }


def to_csv(table: pd.DataFrame) -> str:
    return csv_text(table)


def to_markdown(
    table: pd.DataFrame, effect: pd.DataFrame, grown: Mapping, references: Mapping[int, pd.DataFrame], note: str
) -> str:
    """summary.md: the table per (N, variant), the effect per N and the growth verdict."""
    lines = [
        "# The claims as the team grows: held-out success per team size",
        "",
        note,
        "",
        "Held-out success: the final deterministic policy of each run on the held-out set at that N, mean over seeds "
        "[95% bootstrap CI]; collisions: share of held-out episodes that end in one, split by what was hit; steps: "
        "mean held-out episode length; GFLOP and wall: per training run.",
        "",
        "| N | variant | seeds | held-out success [95% CI] | UAV–UAV collisions | obstacle collisions | steps "
        "| GFLOP/run | wall (s) |",
        "|---:|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in table.itertuples():
        cells = (
            format_rate_ci(r.heldout_success, r.heldout_success_ci_low, r.heldout_success_ci_high),
            format_rate(r.uav_collision_rate),
            format_rate(r.obstacle_collision_rate),
            format_number(r.steps),
            format_count(r.train_gflop),
            format_count(r.wall_seconds),
        )
        lines.append(f"| {r.n_uavs} | {r.variant} | {r.n_seeds} | " + " | ".join(cells) + " |")
    lines += ["", "Reference controllers on the same held-out seeds (success):", ""]
    for n, refs in sorted(references.items()):
        lines.append(f"- N = {n}: " + ", ".join(f"{r.policy} {format_rate(r.success_rate)}" for r in refs.itertuples()))
    lines += ["", "## The attention effect per N", "", "| N | attention − baseline [95% CI] |", "|---:|---:|"]
    for r in effect.itertuples():
        lines.append(f"| {r.n_uavs} | {format_points_ci(r.effect, r.ci_low, r.ci_high)} |")
    word = grown["verdict"] + (" (contradicted)" if grown["contradicted"] else "")
    lines += [
        "",
        f"**Claim: {GROWTH_CLAIM}. Verdict: {word}.** Slope of the effect against N: "
        f"{format_points_ci(grown['slope'], grown['ci_low'], grown['ci_high'])} per UAV "
        "(least squares over the team sizes; the seeds of every N and critic resampled independently; the claims' "
        "verdict rule).",
    ]
    return "\n".join(lines) + "\n"


SOURCE_COLUMNS = ["element", "n_uavs", "name", "y", "low", "high"]


def source_data(table: pd.DataFrame, references: Mapping[int, pd.DataFrame]) -> pd.DataFrame:
    """What the chart plots: each critic's held-out success and CI per team size (``critic``) and each reference
    controller's success per team size (``reference``)."""
    rows = [
        {"element": "critic", "n_uavs": r.n_uavs, "name": r.variant, "y": r.heldout_success}
        | {"low": r.heldout_success_ci_low, "high": r.heldout_success_ci_high}
        for r in table.itertuples()
    ]
    rows += [
        {"element": "reference", "n_uavs": n, "name": r.policy, "y": r.success_rate}
        for n, refs in sorted(references.items())
        for r in refs.itertuples()
    ]
    return pd.DataFrame(rows, columns=SOURCE_COLUMNS)


def draw(source: pd.DataFrame) -> Figure:
    """The chart from its source data alone."""
    critics = source[source["element"] == "critic"]
    table = pd.DataFrame(
        {
            "n_uavs": critics["n_uavs"].astype("int64"),
            "variant": critics["name"],
            "heldout_success": critics["y"],
            "heldout_success_ci_low": critics["low"],
            "heldout_success_ci_high": critics["high"],
        }
    )
    levels = source[source["element"] == "reference"]
    references = {
        int(n): pd.DataFrame({"policy": part["name"], "success_rate": part["y"]}).reset_index(drop=True)
        for n, part in levels.groupby("n_uavs", sort=True)
    }
    return render(table.reset_index(drop=True), references)


def render(table: pd.DataFrame, references: Mapping[int, pd.DataFrame]) -> Figure:
    """Held-out success against N for both critics (95% CI bars) with each reference controller's level per N."""
    with matplotlib.rc_context(FIGURE_RC):
        fig = Figure(figsize=(6.4, 4.0))
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        sizes = sorted(table["n_uavs"].unique())
        offsets = {TREATMENT: -0.08, CONTROL: 0.08}
        for variant, style in VARIANT_STYLES.items():
            part = table[table["variant"] == variant]
            if part.empty:
                continue
            x = part["n_uavs"].to_numpy(dtype=float) + offsets[variant]
            y = part["heldout_success"].to_numpy()
            err = np.vstack([y - part["heldout_success_ci_low"], part["heldout_success_ci_high"] - y])
            ax.errorbar(x, y, yerr=err, capsize=3, linewidth=1.3, **style, label=f"{variant} critic (95% CI)")
        ax.set_xlim(min(sizes) - 0.5, max(sizes) + 2.4)
        ax.set_ylim(-0.02, 1.02)
        ends = []  # each reference's level at the largest N, labelled beside it (spread apart, clear of the markers)
        for policy, style in curves.REFERENCE_STYLES.items():
            levels = [
                (n, float(refs.loc[refs["policy"] == policy, "success_rate"].iloc[0]))
                for n, refs in sorted(references.items())
                if policy in set(refs["policy"])
            ]
            if levels:
                ns, values = zip(*levels, strict=True)
                ax.plot(ns, values, linewidth=0.9, **style)
                ends.append((values[-1], heldout.reference_label(policy), style["color"]))
        low, high = ax.get_xlim()
        label_x = (max(sizes) + 0.3 - low) / (high - low)
        heights = curves.spread([(v + 0.02) / 1.04 for v, _, _ in ends], gap=0.06)
        for (value, label, color), y in zip(ends, heights, strict=True):
            ax.annotate(
                label,
                xy=(max(sizes), value),
                xytext=(label_x, y),
                textcoords="axes fraction",
                va="center",
                fontsize=7,
                color=color,
            )
        ax.set_xticks(sizes)
        ax.set_xlabel("team size N (UAVs)")
        ax.set_ylabel("held-out success rate")
        ax.set_title("Held-out success as the team grows")
        ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.16), ncol=2, frameon=False, fontsize=8)
        fig.subplots_adjust(bottom=0.27)
    return fig
