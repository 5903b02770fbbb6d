"""The peer table: our two critics and the peer learners side by side, per configuration, on the held-out set.

Per (configuration, learner): held-out success, mean and 95% bootstrap CI over seeds (each seed's rate over its
held-out episodes), collision rate and steps there, and the mean env steps and wall seconds of a training run
(from provenance.json). Our critics' rows come from their runs' ``final_eval.csv``, the peers' from theirs: the
same seeds, the same held-out set, the same budget in env steps.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

from replication.analysis import aggregate, heldout, stats
from replication.analysis.formats import csv_text, format_count, format_number, format_rate, format_rate_ci

COLUMNS = [
    "configuration",
    "learner",
    "n_seeds",
    "env_steps",
    "heldout_success",
    "heldout_success_low",
    "heldout_success_high",
    "collision_rate",
    "mean_steps",
    "wall_seconds",
]


def table(runs: Sequence[tuple[str, str | Path]], stats_cfg: Mapping) -> pd.DataFrame:
    """One row per (configuration, learner) from ``(configuration, run_dir)`` pairs: configurations in the order
    first seen, learners by name (attention, baseline, sb3_sac, sb3_sac_auto)."""
    rows = []
    for configuration in dict.fromkeys(c for c, _ in runs):
        dirs = [d for c, d in runs if c == configuration]
        seeds = heldout.per_seed(aggregate.load_final_evals(dirs))
        provenance = aggregate.read_provenance(dirs)
        for learner in sorted(set(provenance["variant"])):
            part = seeds[seeds["variant"] == learner]
            success = part["success_rate"].to_numpy(dtype=float)
            mean, low, high = stats.mean_ci(success, stats_cfg["bootstrap_samples"], stats_cfg["seed"])
            timing = provenance[provenance["variant"] == learner]
            rows.append(
                {
                    "configuration": configuration,
                    "learner": learner,
                    "n_seeds": len(part),
                    "env_steps": float(timing["env_steps"].mean()),
                    "heldout_success": float(mean),
                    "heldout_success_low": float(low),
                    "heldout_success_high": float(high),
                    "collision_rate": float(part["collision_rate"].mean()),
                    "mean_steps": float(part["mean_steps"].mean()),
                    "wall_seconds": float(timing["wall_seconds"].mean()),
                }
            )
    return pd.DataFrame(rows, columns=COLUMNS)


def to_csv(frame: pd.DataFrame) -> str:
    return csv_text(frame)


def to_markdown(frame: pd.DataFrame) -> str:
    """The table for reading: held-out success [95% CI] per configuration and learner."""
    lines = [
        "# Is the learner the limit? Our SAC beside stable-baselines3's SAC",
        "",
        "Final deterministic policies on the held-out set (the seeds of eval.csv and 200 reference seeds), mean "
        "[95% bootstrap CI] over seeds. attention and baseline are our SAC with either critic; sb3_sac is "
        "stable-baselines3's SAC, centralised (one policy over every UAV's observation row, the joint action, the "
        "team reward), with the paper's fixed entropy coefficient 0.2, and sb3_sac_auto the same with SB3's "
        "automatic entropy tuning. Every learner trains for the env steps of our baseline runs of the configuration.",
        "",
        "| configuration | learner | seeds | env steps | held-out success [95% CI] | collision | steps | wall (s) |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in frame.itertuples():
        cells = [
            r.configuration,
            r.learner,
            str(r.n_seeds),
            format_count(r.env_steps),
            format_rate_ci(r.heldout_success, r.heldout_success_low, r.heldout_success_high),
            format_rate(r.collision_rate),
            format_number(r.mean_steps),
            format_count(r.wall_seconds),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def peer_rows(path: str | Path, configuration: str, learners: Sequence[str]) -> pd.DataFrame:
    """The rows of ``learners`` for ``configuration`` in a peer.csv (empty when it has none)."""
    frame = aggregate.read_table(path, COLUMNS, "peer table")
    return frame[(frame["configuration"] == configuration) & frame["learner"].isin(learners)].reset_index(drop=True)
