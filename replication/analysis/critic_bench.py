"""What the critic bench measures and draws: does a critic's Q see the crash, on layouts it was fitted on and on others?

Per UAV, the last transition before it reaches the target (a success) and the last before it hits an obstacle (a
crash). AUC: how often Q ranks a success's last step above a crash's (0.5 = blind, 1 = always). Spread ratio: the
success-minus-crash difference of mean Q over the last 3 steps, over that of the realised return G (1 = exact where
the outcome is decided; 0 = flat); the same at the last step alone, where (o, a) decides the outcome, so that an exact
critic's ratio is 1 there whatever the behaviour's noise leaves open before it. corr(Q, G) over every step of the
terminated episodes; Q - G per ending over the last 3 steps.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from replication.contracts import CRASH_WINDOW_STEPS
from replication.outputs import DPI, FIGURE_RC

SUCCESS, CRASH, OTHER = "success", "obstacle_crash", "other"
LAST_STEPS = CRASH_WINDOW_STEPS  # the spread ratio's window before an ending, and the crash window's
SUMMARY_COLUMNS = [
    "critic",
    "design",
    "dataset",
    "split",
    "episodes",
    "updates",
    "auc",
    "spread_ratio",
    "spread_ratio_last",
    "corr",
    "q_minus_g_success",
    "q_minus_g_crash",
    "n_success",
    "n_crash",
    "seconds",
]
DETOUR_COLUMNS = ["critic", "design", "dataset", "pairs", "detour_preferred", "detour_gain"]
SLOPE_COLUMNS = ["critic", "design", "dataset", "pairs", "slope_toward", "slope_cos"]
AGREEMENT_COLUMNS = ["critic", "design", "dataset", "pairs", "exact_toward", "exact_cos"]
ARGMAX_COLUMNS = [
    "critic",
    "design",
    "dataset",
    "pairs",
    "candidates",
    "argmax_moves",
    "argmax_turn_agrees",
    "argmax_gain",
    "argmax_exact_gain",
    "argmax_exact_better",
    "rank_corr",
    "drawn_exact_gain",
    "fixed_exact_gain",
]
ARGMAX_EXACT = ("argmax_exact_gain", "argmax_exact_better", "rank_corr", "drawn_exact_gain", "fixed_exact_gain")
UPDATES_COLUMNS = ["critic", "design", "dataset", "split", "updates", "auc", "spread_ratio"]
DATA_COLUMNS = ["critic", "design", "dataset", "episodes", "auc", "spread_ratio"]


def endings(outcome: str, reached: np.ndarray, collided: np.ndarray) -> np.ndarray:
    """How an episode ended for each UAV: SUCCESS for a UAV that reached the target, CRASH for one that hit an
    obstacle, OTHER for the rest (its team-mates, timeouts, UAV-UAV collisions)."""
    ending = np.full(len(reached), OTHER, dtype=object)
    if outcome == "success":
        ending[np.asarray(reached, dtype=bool)] = SUCCESS
    elif outcome == "collision_obstacle":
        ending[np.asarray(collided, dtype=bool)] = CRASH
    return ending


def crash_window(data, offset: int = 0) -> np.ndarray:
    """(T, N) bool: UAV i hits an obstacle ``offset`` to ``offset + LAST_STEPS - 1`` steps after this transition
    (0: within the episode's last ``LAST_STEPS`` steps, the crash's own step included). A later offset reads a
    critic where a small turn still avoids the obstacle, not only where only a large one does."""
    before = (data.steps_to_end >= offset) & (data.steps_to_end < offset + LAST_STEPS)
    return before[:, None] & (data.ending == CRASH)


def detour(flown: np.ndarray, instead: np.ndarray) -> dict[str, float]:
    """How a score (Q) rates the scripted controller's action against the flown one at each (step, UAV) of a crash
    window: the share of pairs where it prefers the scripted action (ties count half) and the mean gain."""
    gain = np.asarray(instead, dtype=np.float64) - np.asarray(flown, dtype=np.float64)
    if not len(gain):
        return {"pairs": 0, "detour_preferred": math.nan, "detour_gain": math.nan}
    preferred = float(((gain > 0) + 0.5 * (gain == 0)).mean())
    return {"pairs": len(gain), "detour_preferred": preferred, "detour_gain": float(gain.mean())}


def slope(gradient: np.ndarray, step: np.ndarray) -> dict[str, float]:
    """How a critic's slope in the crashing UAV's own action (dQ_i/da_i at the flown action, (P, act_dim)) points
    along the step from the flown action to the scripted controller's (P, act_dim), at each (step, UAV) of a crash
    window: the share of pairs where it leads toward the scripted action (cosine > 0) and the mean cosine (0 where
    either vector is zero). What the actor follows is this slope, not the gap between the two actions' Q."""
    gradient, step = np.asarray(gradient, dtype=np.float64), np.asarray(step, dtype=np.float64)
    if not len(gradient):
        return {"slope_toward": math.nan, "slope_cos": math.nan}
    norms = np.linalg.norm(gradient, axis=1) * np.linalg.norm(step, axis=1)
    cosine = np.divide((gradient * step).sum(axis=1), norms, out=np.zeros(len(norms)), where=norms > 0)
    return {"slope_toward": float((cosine > 0).mean()), "slope_cos": float(cosine.mean())}


def slope_agreement(gradient: np.ndarray, exact: np.ndarray) -> dict[str, float]:
    """How a critic's slope in the crashing UAV's action (P, act_dim) points along the behaviour's own Q's gradient
    there (``exact_slope``, P, act_dim): the share of pairs where ascending one ascends the other, and the mean
    cosine. The yardstick the scripted step stands in for: a turn the other way may avoid the obstacle too."""
    toward = slope(gradient, exact)
    return {"exact_toward": toward["slope_toward"], "exact_cos": toward["slope_cos"]}


def argmax_read(
    values: np.ndarray, turns: np.ndarray, scripted_turn: np.ndarray, exact: np.ndarray | None = None
) -> dict[str, float]:
    """Where a score's (Q's) best candidate for the crashing UAV leads, at each (step, UAV) of a crash window:
    ``values`` (P, C) scores candidate actions whose turn components are ``turns`` (P, C), candidate 0 the flown one
    (ties keep it). The share of pairs whose best leaves the flown action; the share whose best turns from it the way
    the scripted controller's action does (``scripted_turn``, P); the mean gain the score itself sees; and, given the
    behaviour's own Q of every candidate (``exact``, P x C), the mean gain the best truly has, the share of pairs it
    truly improves, and the mean Spearman correlation of the score with the exact Q over each pair's candidates (does
    it order distant actions at all?). Beside them two controls from ``exact`` alone: the true gain of a candidate
    drawn uniformly and that of the one candidate best on average (always turning the same way, known only after the
    fact). What an actor taught by a search over drawn actions would learn, which no slope shows."""
    values, turns = np.asarray(values, dtype=np.float64), np.asarray(turns, dtype=np.float64)
    pairs, candidates = values.shape
    read = {"pairs": pairs, "candidates": candidates}
    if not pairs:
        names = ("argmax_moves", "argmax_turn_agrees", "argmax_gain", *ARGMAX_EXACT)
        return read | dict.fromkeys(names, math.nan)
    pick = np.arange(pairs)
    best = values.argmax(axis=1)
    turned = np.sign(turns[pick, best] - turns[:, 0])
    wanted = np.sign(np.asarray(scripted_turn, dtype=np.float64) - turns[:, 0])
    read |= {
        "argmax_moves": float((best != 0).mean()),
        "argmax_turn_agrees": float(((turned == wanted) & (wanted != 0)).mean()),
        "argmax_gain": float((values[pick, best] - values[:, 0]).mean()),
    } | dict.fromkeys(ARGMAX_EXACT, math.nan)
    if exact is not None:
        from scipy import stats as scipy_stats  # here, not at the top: the redraw draws this module's figures

        exact = np.asarray(exact, dtype=np.float64)
        gain, drawn = exact[pick, best] - exact[:, 0], exact[:, 1:] - exact[:, :1]
        ranked = [scipy_stats.spearmanr(v, e).statistic for v, e in zip(values, exact, strict=True) if _varies(v, e)]
        read |= {
            "argmax_exact_gain": float(gain.mean()),
            "argmax_exact_better": float((gain > 0).mean()),
            "rank_corr": float(np.mean(ranked)) if ranked else math.nan,
            "drawn_exact_gain": float(drawn.mean()),
            "fixed_exact_gain": float(drawn.mean(axis=0).max()),
        }
    return read


def exact_argmax_read(
    even: np.ndarray, odd: np.ndarray, turns: np.ndarray, scripted_turn: np.ndarray
) -> dict[str, float]:
    """``argmax_read`` of the behaviour's own Q from two halves of its rollouts (P, C each): the best candidate chosen
    on one half and its gain scored on the other, both ways, averaged (a choice scored on the noise it was chosen
    on gains more than the best truly does); ``argmax_gain`` keeps the choice on all rollouts scored on them, and
    ``rank_corr`` is the halves' agreement on each pair's order: the most a critic's correlation can reach."""
    values = (even + odd) / 2
    read = argmax_read(values, turns, scripted_turn, values)
    crossed = [argmax_read(chosen, turns, scripted_turn, scored) for chosen, scored in ((even, odd), (odd, even))]
    for name in ("argmax_exact_gain", "argmax_exact_better"):
        read[name] = float(np.mean([r[name] for r in crossed]))
    from scipy import stats as scipy_stats

    halves = [scipy_stats.spearmanr(e, o).statistic for e, o in zip(even, odd, strict=True) if _varies(e, o)]
    return read | {"rank_corr": float(np.mean(halves)) if halves else math.nan}


def argmax_markdown(table: pd.DataFrame) -> str:
    """argmax.md: per critic and dataset, where its best candidate action for the crashing UAV leads and what that
    truly gains (the behaviour's own Q's row: the most a search over the same candidates gains)."""
    lines = [
        "| dataset | critic | design | pairs | candidates | leaves the flown action | turns as the scripted one"
        " | gain by its own Q | true gain | truly better | rank corr. with the exact Q | a drawn candidate's true gain"
        " | the best fixed candidate's |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in table.itertuples():
        values = f"{r.argmax_moves:.3f} | {r.argmax_turn_agrees:.3f} | {r.argmax_gain:+.3f}"
        truth = "– | – | – | – | –"  # no exact values of the candidates for this dataset
        if np.isfinite(r.argmax_exact_gain):
            truth = f"{r.argmax_exact_gain:+.3f} | {r.argmax_exact_better:.3f} | {r.rank_corr:+.3f}"
            truth += f" | {r.drawn_exact_gain:+.3f} | {r.fixed_exact_gain:+.3f}"
        lines.append(f"| {r.dataset} | {r.critic} | {r.design} | {r.pairs} | {r.candidates} | {values} | {truth} |")
    return "\n".join(lines) + "\n"


def _pairs_markdown(table: pd.DataFrame, share: str, mean: str, share_header: str, mean_header: str) -> str:
    """A table, a row per critic and dataset, of a share over the crash-window pairs and a mean (signed)."""
    lines = [
        f"| dataset | critic | design | pairs | {share_header} | {mean_header} |",
        "|---|---|---|---:|---:|---:|",
    ]
    for r in table.itertuples():
        values = f"{getattr(r, share):.3f} | {getattr(r, mean):+.3f}"
        lines.append(f"| {r.dataset} | {r.critic} | {r.design} | {r.pairs} | {values} |")
    return "\n".join(lines) + "\n"


def agreement_markdown(table: pd.DataFrame) -> str:
    """slope_exact.md: per critic and dataset, how Q's slope in the crashing UAV's action points along the exact one."""
    return _pairs_markdown(table, "exact_toward", "exact_cos", "slope along the exact Q's", "mean cosine")


def slope_markdown(table: pd.DataFrame) -> str:
    """slope.md: per critic and dataset, how Q's slope in the crashing UAV's action points at the scripted one."""
    return _pairs_markdown(table, "slope_toward", "slope_cos", "slope toward the scripted action", "mean cosine")


def detour_markdown(table: pd.DataFrame) -> str:
    """detour.md: per critic and dataset, how often Q prefers the scripted action where the flown one crashes."""
    return _pairs_markdown(table, "detour_preferred", "detour_gain", "scripted action preferred", "mean Q gain")


def crash_step(data) -> np.ndarray:
    """(T, N) bool: this transition is the one in which UAV i hits an obstacle."""
    return (data.steps_to_end == 0)[:, None] & (data.ending == CRASH)


def auc(positive: np.ndarray, negative: np.ndarray) -> float:
    """P(a positive scores above a negative), ties counting half (the Mann-Whitney U over both counts)."""
    if not len(positive) or not len(negative):
        return math.nan
    from scipy import stats as scipy_stats

    ranks = scipy_stats.rankdata(np.concatenate((positive, negative)))
    u = ranks[: len(positive)].sum() - len(positive) * (len(positive) + 1) / 2
    return float(u / (len(positive) * len(negative)))


def measure(score: np.ndarray, data, ranks_only: bool = False) -> dict[str, float]:
    """The bench's numbers for a score (T, N) per transition and UAV (Q, or a classifier's safety score); with
    ``ranks_only`` only the AUC (a score that is not a return has no spread ratio, correlation or bias)."""
    last = (data.steps_to_end == 0)[:, None]
    window = (data.steps_to_end < LAST_STEPS)[:, None]
    success, crash = data.ending == SUCCESS, data.ending == CRASH
    out = {
        "auc": auc(score[last & success], score[last & crash]),
        "n_success": int((last & success).sum()),
        "n_crash": int((last & crash).sum()),
    }
    if ranks_only:
        blind = ("spread_ratio", "spread_ratio_last", "corr", "q_minus_g_success", "q_minus_g_crash")
        return {**out, **dict.fromkeys(blind, math.nan)}
    g = data.returns.astype(np.float64)
    both = out["n_success"] and out["n_crash"]
    known = np.isfinite(g)
    return {
        **out,
        "spread_ratio": _spread_ratio(score, g, window & success, window & crash) if both else math.nan,
        "spread_ratio_last": _spread_ratio(score, g, last & success, last & crash) if both else math.nan,
        "corr": float(np.corrcoef(score[known], g[known])[0, 1]) if _varies(score[known], g[known]) else math.nan,
        "q_minus_g_success": float((score - g)[window & success].mean()) if out["n_success"] else math.nan,
        "q_minus_g_crash": float((score - g)[window & crash].mean()) if out["n_crash"] else math.nan,
    }


MEASURED = SUMMARY_COLUMNS[SUMMARY_COLUMNS.index("auc") : SUMMARY_COLUMNS.index("seconds")]


def _spread_ratio(score: np.ndarray, g: np.ndarray, success: np.ndarray, crash: np.ndarray) -> float:
    """(mean score - mean G difference between the success and the crash rows), as a ratio: 1 = exact."""
    g_spread = g[success].mean() - g[crash].mean()
    return float((score[success].mean() - score[crash].mean()) / g_spread) if g_spread else math.nan


def _varies(*arrays: np.ndarray) -> bool:
    """Whether each array has more than two values and is not constant: a correlation is defined."""
    return all(len(a) > 2 and np.ptp(a) > 0 for a in arrays)


def row(key: Mapping, episodes: int, updates: int, scores: Mapping, seconds: float) -> dict:
    """One summary row (``SUMMARY_COLUMNS``): ``key`` gives critic, design, dataset and split."""
    head = {"critic": key["critic"], "design": key["design"], "dataset": key["dataset"], "split": key["split"]}
    return {**head, "episodes": episodes, "updates": updates, **{k: scores[k] for k in MEASURED}, "seconds": seconds}


def describe(scores: Mapping) -> str:
    """One line of a measurement, for progress output."""
    return f"AUC {scores['auc']:.3f}, spread ratio {scores['spread_ratio']:.2f}"


def summary_markdown(summary: pd.DataFrame) -> str:
    """The summary as a table: one row per (dataset, critic, design), training and held-out side by side."""
    wide = summary.pivot_table(
        index=["dataset", "critic", "design"],
        columns="split",
        values=["auc", "spread_ratio", "spread_ratio_last", "corr"],
        sort=False,
    )
    shown = [("auc", "train"), ("auc", "heldout"), ("spread_ratio", "train"), ("spread_ratio", "heldout")]
    shown += [("spread_ratio_last", "heldout"), ("corr", "heldout")]
    lines = [
        "| dataset | critic | design | AUC train | AUC held-out | spread ratio train | spread ratio held-out "
        "| last-step ratio held-out | corr held-out |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for (dataset, critic, design), values in wide.iterrows():
        cells = [values.get(column, math.nan) for column in shown]
        numbers = " | ".join("–" if math.isnan(c) else f"{c:.3f}" for c in cells)
        lines.append(f"| {dataset} | {critic} | {design} | {numbers} |")
    return "\n".join(lines) + "\n"


def _panels(keys: list[str], title: str) -> tuple[Figure, list]:
    with matplotlib.rc_context(FIGURE_RC):
        fig = Figure(figsize=(4.2 * len(keys), 4.2), dpi=DPI)
        FigureCanvasAgg(fig)
        axes = fig.subplots(1, len(keys), squeeze=False)[0]
        fig.suptitle(title, fontsize=10)
    return fig, list(axes)


def _legend(fig: Figure, colours: Mapping[str, tuple]) -> None:
    """One legend of every design below the panels (each panel may show only some), then the layout."""
    handles = [Line2D([], [], color=colour, lw=1.3, label=design) for design, colour in colours.items()]
    fig.legend(handles=handles, loc="lower center", ncol=min(3, len(handles)), fontsize=7, frameon=False)
    rows = math.ceil(len(handles) / 3)
    fig.tight_layout(rect=(0, 0.05 + 0.045 * rows, 1, 1))


def palette() -> list[tuple]:
    """A colour per design: tab10's ten, then tab20's ten lighter ones (the first ten keep tab10's order)."""
    return [*matplotlib.colormaps["tab10"].colors, *matplotlib.colormaps["tab20"].colors[1::2]]


def _draw(source: pd.DataFrame, title: str, plot: Callable, xlabel: str, ylabel: str, log_x: bool = False) -> Figure:
    """One panel per (dataset, critic), ``plot(ax, rows of one design, colour)`` per design, one legend below."""
    keys = sorted({(d, c) for d, c in zip(source["dataset"], source["critic"], strict=True)})
    designs = sorted(source["design"].unique())
    colours = palette()
    if len(designs) > len(colours):
        raise ValueError(f"{len(designs)} designs in one figure, expected at most {len(colours)} (one colour each)")
    colours = dict(zip(designs, colours, strict=False))
    with matplotlib.rc_context(FIGURE_RC):
        fig, axes = _panels([f"{d}/{c}" for d, c in keys], title)
        for ax, (dataset, critic) in zip(axes, keys, strict=True):
            part = source[(source["dataset"] == dataset) & (source["critic"] == critic)]
            for design in designs:
                plot(ax, part[part["design"] == design], colours[design])
            ax.axhline(0.5, color="grey", lw=0.8, ls=":")
            if log_x:
                ax.set_xscale("log")
            ax.set(title=f"{critic} critic, {dataset} data", xlabel=xlabel, ylim=(0.0, 1.02))
            ax.set_ylabel(ylabel)
        _legend(fig, colours)
    return fig


def draw_updates(source: pd.DataFrame) -> Figure:
    """Held-out (solid) and training (dashed) AUC against updates, one panel per (dataset, critic), a line per design:
    a gap that opens as the updates go on is a critic memorising the training layouts."""

    def plot(ax, rows: pd.DataFrame, colour) -> None:
        for split, style in (("heldout", "-"), ("train", "--")):
            line = rows[rows["split"] == split]
            if len(line):
                ax.plot(line["updates"], line["auc"], style, color=colour, lw=1.3)

    title = "Critic bench: does Q rank a success above a crash?"
    return _draw(source, title, plot, "critic updates", "AUC (dashed: training layouts)")


def draw_data(source: pd.DataFrame) -> Figure:
    """Held-out AUC against the training episodes fitted, one panel per (dataset, critic), a line per design."""

    def plot(ax, rows: pd.DataFrame, colour) -> None:
        line = rows.sort_values("episodes")
        ax.plot(line["episodes"], line["auc"], "o-", color=colour, lw=1.3, ms=3)

    title = "Critic bench: held-out AUC against data"
    return _draw(source, title, plot, "training episodes", "held-out AUC", log_x=True)
