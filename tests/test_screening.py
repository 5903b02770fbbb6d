"""The screening summary's learning-speed column: when training first passes the straight controller."""

import pandas as pd
import pytest

from replication.analysis import screening
from replication.errors import RunFileError


def episodes_with_success(per_seed: dict[int, list[int]]) -> pd.DataFrame:
    rows = [
        {"variant": "baseline", "seed": seed, "episode": k + 1, "success": s}
        for seed, successes in per_seed.items()
        for k, s in enumerate(successes)
    ]
    return pd.DataFrame(rows)


def test_the_first_bin_whose_seed_mean_reaches_the_level_is_reported_by_its_last_episode():
    # bins of 2: seed means 0.0, 0.5, 0.75 -> first >= 0.5 is the second bin (episodes 3-4)
    frame = episodes_with_success({0: [0, 0, 1, 1, 1, 1], 1: [0, 0, 0, 0, 1, 0]})
    assert screening.first_bin_reaching(frame, "baseline", 0.5, 2) == 4
    assert screening.first_bin_reaching(frame, "baseline", 0.75, 2) == 6
    assert screening.first_bin_reaching(frame, "baseline", 0.8, 2) is None


def test_reference_success_names_the_missing_policy():
    references = pd.DataFrame({"policy": ["random", "scripted"], "success_rate": [0.1, 1.0]})
    assert screening.reference_success(references, "scripted") == 1.0
    with pytest.raises(RunFileError, match="no row for policy 'straight' \\(found random, scripted\\)"):
        screening.reference_success(references, "straight")


def test_the_chart_ranks_scenarios_by_their_best_critic_with_ties_alphabetical():
    means = pd.Series(
        [0.2, 0.6, 0.5, 0.4, 0.5],
        index=pd.MultiIndex.from_tuples(
            [("a", "attention"), ("a", "baseline"), ("b", "baseline"), ("c", "attention"), ("d", "baseline")],
            names=["scenario", "variant"],
        ),
    )
    # bottom row to top: c (0.4), then b and d tied at 0.5 in name order, then a (its baseline's 0.6)
    assert screening.ranked(means) == ["c", "b", "d", "a"]
