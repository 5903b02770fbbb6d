"""The compute claim's training GFLOP of each run: its update rounds times the GFLOP of one round.

A run of the UAV world records that GFLOP in its provenance.json (``contracts.ROUND_GFLOP_FIELD``), so the claims,
the screening summary and the team-size study read it without importing torch; a run trained before it was recorded
is counted here by the same count (``learn.flops.round_gflop``), to the same float.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from replication.contracts import ROUND_GFLOP_FIELD


def with_train_gflop(provenance: pd.DataFrame, cfg: Mapping) -> pd.DataFrame:
    """``provenance`` (``aggregate.read_provenance``'s frame) with ``train_gflop``: each run's update rounds times the
    GFLOP of one round, as every run recorded it, else counted at ``cfg``'s sizes (its env and sac sections)."""
    recorded = provenance.get(ROUND_GFLOP_FIELD)
    if recorded is None or recorded.isna().any():
        from replication.learn import flops
        from replication.world.env import MultiUAVEnv

        env = MultiUAVEnv(config=cfg["env"])
        per_round = {v: flops.round_gflop(v, cfg["sac"], env) for v in provenance["variant"].unique()}
        recorded = provenance["variant"].map(per_round)
    runs = provenance.drop(columns=[ROUND_GFLOP_FIELD], errors="ignore")
    return runs.assign(train_gflop=provenance["update_rounds"] * recorded)
