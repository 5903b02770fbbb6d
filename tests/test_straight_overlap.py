"""Where a policy flies against `straight`: the held-out layouts split by both outcomes, checked by hand and on the
real held-out env, where straight against itself agrees on every layout."""

import pandas as pd
import pytest
import yaml

from replication import cli, config
from replication.analysis import straight_overlap
from replication.episodes.evaluation import final_eval, reference_controllers
from replication.errors import RunFileError


def _episodes(scenario: str, outcomes: list[str], seed: int = 0) -> pd.DataFrame:
    return pd.DataFrame(
        {"scenario": scenario, "variant": "baseline", "seed": seed, "env_seed": range(len(outcomes))}
    ).assign(outcome=outcomes)


def test_each_layout_is_counted_by_the_policy_s_outcome_and_straight_s():
    straight = _episodes("s", ["success", "success", "collision_obstacle", "collision_obstacle"])
    policy = _episodes("s", ["success", "collision_obstacle", "success", "collision_uav"])
    row = straight_overlap.rows(policy, straight).iloc[0]
    assert (row.both, row.policy_only, row.straight_only, row.neither) == (1, 1, 1, 1)
    assert row.success_rate == row.straight_success_rate == 0.5 and row.agreement == 0.5
    markdown = straight_overlap.to_markdown(straight_overlap.rows(policy, straight))
    assert "| s | baseline | 1 | 4 | 50.0% | 50.0% | 1 | 1 | 1 | 50.0% |" in markdown
    with pytest.raises(RunFileError, match=r"s's held-out layouts \[4\] were not flown by straight"):
        straight_overlap.rows(_episodes("s", ["success"] * 5), straight)


def test_straight_flown_as_a_run_agrees_with_straight_on_every_held_out_layout(tmp_path):
    cfg = config.load(["config.yaml", "tests/smoke.yaml"])
    run_config = tmp_path / "config.yaml"
    run_config.write_text(yaml.safe_dump(cfg))
    run_dir = tmp_path / "baseline" / "seed0"
    run_dir.mkdir(parents=True)
    flown = final_eval(reference_controllers(cfg)["straight"], cfg, "baseline", 0)
    flown.to_csv(run_dir / "final_eval.csv", index=False)
    out_csv, out_md = tmp_path / "overlap.csv", tmp_path / "overlap.md"
    argv = ["straight-overlap", "--scenario", f"smoke:{run_config}", "--run", f"smoke:{run_dir}"]
    assert cli.main([*argv, "--out-csv", str(out_csv), "--out-md", str(out_md)]) == 0
    row = pd.read_csv(out_csv).iloc[0]
    assert row.agreement == 1.0 and row.policy_only == row.straight_only == 0
    assert row.episodes == cfg["train"]["eval_episodes"] + 200 and 0 < row.success_rate < 1
    unknown = ["straight-overlap", "--scenario", f"smoke:{run_config}", "--run", f"other:{run_dir}"]
    assert cli.main([*unknown, "--out-csv", str(out_csv), "--out-md", str(out_md)]) == 2
