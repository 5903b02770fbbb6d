"""The critic bench (issue 44): its quick size end to end through the CLI, its metrics on hand-made cases, its
layouts, and that it fits the critic with training's own critic step."""

import collections
import dataclasses
import math
import types

import numpy as np
import pandas as pd
import pytest
import torch

from replication import cli, config, source_data
from replication.analysis import critic_bench as metrics
from replication.checks import critic_bench
from replication.learn import counterfactual
from replication.learn import critic_step as critic_step_module
from replication.learn.schedule import Schedule
from replication.learn.train import demonstration_steps, eval_env_seeds, uav_env_factory


@pytest.fixture(scope="module")
def quick_bench(tmp_path_factory):
    """``critic-bench --quick`` of two designs and the data curve, both critics, into a fresh folder."""
    out = tmp_path_factory.mktemp("critic_bench")
    argv = ["critic-bench", "--quick", "--designs", "sac,collision+terminal25", "--data-sizes", "6,24"]
    argv += ["--exact-rollouts", "2", "--argmax-grid", "3", "--out"]
    assert cli.main([*argv, str(out)]) == 0
    return out


def test_the_quick_bench_writes_the_summary_contract_and_its_figures_with_their_source_data(quick_bench):
    summary = pd.read_csv(quick_bench / "summary.csv")
    contract = ["critic", "design", "dataset", "split", "episodes", "updates", "auc", "spread_ratio"]
    assert list(summary.columns[:8]) == contract
    assert "corr" in summary.columns
    keys = set(zip(summary["critic"], summary["design"], summary["split"], strict=True))
    for critic in ("attention", "baseline"):
        for design in ("sac", "collision+terminal25", "monte_carlo"):
            assert {(critic, design, "train"), (critic, design, "heldout")} <= keys
    assert {("per_uav", "classifier", "train"), ("per_uav", "classifier", "heldout")} <= keys
    exact = summary[summary["design"] == "exact_q"]
    assert list(zip(exact["critic"], exact["split"], strict=True)) == [("behaviour", "heldout")]
    assert (exact["episodes"] == critic_bench.QUICK.heldout_episodes).all()
    detour = source_data.read(quick_bench / "detour.csv", metrics.DETOUR_COLUMNS)
    fitted = [[c, d, "mix"] for c in ("attention", "baseline") for d in ("sac", "collision+terminal25")]
    fitted.append(["per_uav", "classifier", "mix"])  # the reference read as a critic is: what the inputs allow
    assert detour[["critic", "design", "dataset"]].values.tolist() == [*fitted, ["behaviour", "exact_q", "mix"]]
    assert (detour["pairs"] > 0).all(), "every critic read on the same crash windows"
    assert detour["pairs"].nunique() == 1
    slope = source_data.read(quick_bench / "slope.csv", metrics.SLOPE_COLUMNS)  # the exact gradient's slope too
    assert slope[["critic", "design", "dataset"]].values.tolist() == [*fitted, ["behaviour", "exact_q", "mix"]]
    assert slope["slope_cos"].between(-1, 1).all() and slope["slope_toward"].between(0, 1).all()
    assert "| mix | baseline | sac |" in (quick_bench / "slope.md").read_text()
    agreement = source_data.read(quick_bench / "slope_exact.csv", metrics.AGREEMENT_COLUMNS)
    keys = ["critic", "design", "dataset"]
    assert agreement[keys].values.tolist() == slope[keys].values.tolist()
    assert agreement["exact_cos"].between(-1, 1).all() and (agreement["pairs"] == detour["pairs"].iloc[0]).all()
    gradient = pd.read_csv(quick_bench / "exact_slope.csv")
    assert len(gradient) == detour["pairs"].iloc[0] and (gradient["rollouts"] == 2).all()
    argmax = source_data.read(quick_bench / "argmax.csv", metrics.ARGMAX_COLUMNS)  # every critic's best of 3 x 3
    assert argmax[keys].values.tolist() == [*fitted, ["behaviour", "exact_q", "mix"]]
    assert (argmax["candidates"] == 10).all() and (argmax["pairs"] == detour["pairs"].iloc[0]).all()
    assert argmax[["argmax_moves", "argmax_turn_agrees", "argmax_exact_better"]].stack().between(0, 1).all()
    exact = argmax[argmax["design"] == "exact_q"].iloc[0]
    assert exact["argmax_gain"] > 0 and np.isfinite(exact["argmax_exact_gain"]), "chosen on half, scored on the other"
    assert argmax["rank_corr"].between(-1, 1).all()
    assert argmax["drawn_exact_gain"].nunique() == 1 and argmax["fixed_exact_gain"].nunique() == 1, "the data's own"
    values = pd.read_csv(quick_bench / "exact_argmax.csv")
    assert len(values) == 10 * detour["pairs"].iloc[0] and (values["grid"] == 3).all()
    assert "| mix | behaviour | exact_q |" in (quick_bench / "argmax.md").read_text()
    summary = summary[summary["design"] != "exact_q"]
    assert (summary["episodes"] == critic_bench.QUICK.train_episodes).all()
    assert summary["auc"].dropna().between(0, 1).all() and summary["auc"].notna().any()
    for stem, columns in (("auc_vs_updates", metrics.UPDATES_COLUMNS), ("auc_vs_data", metrics.DATA_COLUMNS)):
        assert (quick_bench / f"{stem}.png").stat().st_size > 0 and (quick_bench / f"{stem}.svg").is_file()
        source = source_data.read(quick_bench / f"{stem}.source.csv", columns)
        assert len(source)
    data = pd.read_csv(quick_bench / "auc_vs_data.source.csv")
    assert sorted(data["episodes"].unique()) == [6, 24]  # the data curve may go past the fitted set
    assert "| mix | baseline | sac |" in (quick_bench / "summary.md").read_text()


def test_a_second_call_replaces_its_own_rows_and_keeps_the_others(quick_bench, capsys):
    before = pd.read_csv(quick_bench / "summary.csv")
    agreement_before = pd.read_csv(quick_bench / "slope_exact.csv")
    argmax_before = pd.read_csv(quick_bench / "argmax.csv")
    assert (
        cli.main(
            [
                "critic-bench",
                "--quick",
                "--variants",
                "baseline",
                "--designs",
                "sac",
                "--no-references",
                "--argmax-grid",
                "3",
                "--out",
                str(quick_bench),
            ]
        )
        == 0
    )
    after = pd.read_csv(quick_bench / "summary.csv")
    assert len(after) == len(before)
    key = ["critic", "design", "dataset", "split"]
    # ... its critic compared again with the exact gradient and candidate values the first call stored: the same
    printed = capsys.readouterr().out
    assert "compared with the exact one" in printed and "scored by the exact values" in printed
    argmax = pd.read_csv(quick_bench / "argmax.csv")
    pd.testing.assert_frame_equal(
        argmax.sort_values(key[:3]).reset_index(drop=True),
        argmax_before.sort_values(key[:3]).reset_index(drop=True),
    )
    agreement = pd.read_csv(quick_bench / "slope_exact.csv")
    pd.testing.assert_frame_equal(
        agreement.sort_values(key[:3]).reset_index(drop=True),
        agreement_before.sort_values(key[:3]).reset_index(drop=True),
    )
    pd.testing.assert_frame_equal(
        after.drop(columns="seconds").sort_values(key).reset_index(drop=True),
        before.drop(columns="seconds").sort_values(key).reset_index(drop=True),
    )


def test_the_redraw_knows_the_bench_s_figures_and_gives_their_bytes_back(quick_bench):
    from replication.commands import redraw

    figures = redraw.survey(quick_bench)
    assert {png.stem for png in figures} == {"auc_vs_updates", "auc_vs_data"}
    assert redraw.check(figures) == ([], 2)


def test_a_figure_that_cannot_be_drawn_leaves_the_bench_s_folder_as_it_was(quick_bench, monkeypatch):
    before = {p.name: p.read_bytes() for p in quick_bench.iterdir()}

    def fails(source):
        raise ValueError("cannot draw")

    monkeypatch.setattr(metrics, "draw_data", fails)
    argv = ["critic-bench", "--quick", "--variants", "baseline", "--designs", "terminal25", "--no-references"]
    with pytest.raises(ValueError, match="cannot draw"):
        cli.main([*argv, "--data-sizes", "6", "--out", str(quick_bench)])
    assert {p.name: p.read_bytes() for p in quick_bench.iterdir()} == before


def test_a_curve_figure_gives_each_of_up_to_twenty_designs_its_own_colour_and_refuses_more():
    rows = [
        {"critic": "baseline", "design": f"d{i:02d}", "dataset": "mix", "split": "heldout", "updates": u, "auc": 0.5}
        for i in range(21)
        for u in (1, 2)
    ]
    source = pd.DataFrame(rows, columns=metrics.UPDATES_COLUMNS)
    fig = metrics.draw_updates(source[source["design"] != "d20"])
    colours = [tuple(line.get_color()) for line in fig.axes[0].get_lines() if line.get_linestyle() == "-"]
    assert len(set(colours)) == 20
    with pytest.raises(ValueError, match="21 designs in one figure, expected at most 20"):
        metrics.draw_updates(source)


class _Data:
    """Two episodes of two UAVs: UAV 0 succeeds in episode 0, UAV 1 crashes in episode 1; 4 steps each."""

    def __init__(self, returns):
        self.steps_to_end = np.array([3, 2, 1, 0, 3, 2, 1, 0])
        self.ending = np.array([[metrics.SUCCESS, metrics.OTHER]] * 4 + [[metrics.OTHER, metrics.CRASH]] * 4)
        self.returns = np.asarray(returns, dtype=np.float64)


def test_an_exact_critic_has_auc_1_and_spread_ratio_1_and_a_flat_one_auc_one_half_and_ratio_0():
    g = np.array([[1.0, 0.1], [1.2, 0.1], [1.5, 0.1], [2.0, 0.1], [0.0, -1.0], [0.0, -1.5], [0.0, -2.0], [0.0, -2.5]])
    data = _Data(g)
    exact = metrics.measure(g, data)
    assert exact["auc"] == 1.0 and exact["spread_ratio"] == pytest.approx(1.0) and exact["corr"] == pytest.approx(1.0)
    assert exact["spread_ratio_last"] == pytest.approx(1.0)
    assert exact["q_minus_g_success"] == 0 and exact["q_minus_g_crash"] == 0
    flat = metrics.measure(np.zeros_like(g), data)
    assert flat["auc"] == 0.5 and flat["spread_ratio"] == 0.0
    assert flat["q_minus_g_crash"] == pytest.approx(2.0)  # Q 0 against G -1.5, -2, -2.5 before the crash
    assert math.isnan(metrics.measure(g, data, ranks_only=True)["spread_ratio"])
    assert metrics.auc(np.array([1.0, 0.0]), np.array([0.5])) == 0.5


def test_endings_name_the_uav_that_reached_the_target_and_the_one_that_hit_an_obstacle():
    reached, collided = np.array([False, True, False]), np.array([True, False, False])
    assert list(metrics.endings("success", reached, collided)) == [metrics.OTHER, metrics.SUCCESS, metrics.OTHER]
    crash = metrics.endings("collision_obstacle", reached, collided)
    assert list(crash) == [metrics.CRASH, metrics.OTHER, metrics.OTHER]
    assert set(metrics.endings("timeout", reached, collided)) == {metrics.OTHER}


def test_the_bench_s_layouts_are_disjoint_from_each_other_and_from_the_dag_s_held_out_seeds():
    train, heldout = critic_bench.layouts("train", 400), critic_bench.layouts("heldout", 100)
    assert len(set(train)) == 400 and not set(train) & set(heldout)
    assert not (set(train) | set(heldout)) & set(eval_env_seeds(critic_bench.HELDOUT_SEED_COUNT))


def test_the_bench_fits_with_training_s_critic_step_and_the_behaviour_s_next_action(monkeypatch):
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    sizes = critic_bench.QUICK
    data = critic_bench.collect(cfg, critic_bench.controller_mix(cfg), "train", 4)
    assert np.isfinite(data.returns[data.terminated.astype(bool)]).all()
    fewer = critic_bench.collect(cfg, critic_bench.controller_mix(cfg), "train", 2)  # an episode's own noise stream
    assert np.array_equal(fewer.action, data.first(2).action) and np.array_equal(fewer.returns, data.first(2).returns)
    seen = []
    real = critic_step_module.critic_step

    def counting(agent, buffer, rng, *rest):
        seen.append(buffer.fields)
        return real(agent, buffer, rng, *rest)

    monkeypatch.setattr(critic_bench, "critic_step", counting)
    critic_bench.fit_td(cfg, "baseline", "sac", data, data, sizes)
    assert len(seen) == sizes.updates and "next_action" in seen[0]


def test_a_policy_target_design_draws_a_prime_from_the_policy_that_flew_the_data_with_its_entropy_term(monkeypatch):
    """policy_target: the target as SAC's critic step takes it (a' ~ pi(o'), alpha log pi in), the data held fixed."""
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    policy = critic_bench._agent(cfg, "baseline", "sac", critic_bench.QUICK, (3, 31, 2), 1)
    data = critic_bench.collect(cfg, critic_bench.trained_policy(cfg, policy), "train", 2)
    fields, drawn = [], []
    real_step, real_sample = critic_step_module.critic_step, policy.actor.sample

    def stepping(agent, buffer, rng, *rest):
        fields.append(buffer.fields)
        return real_step(agent, buffer, rng, *rest)

    def sampling(obs):
        drawn.append(len(obs))
        return real_sample(obs)

    monkeypatch.setattr(critic_bench, "critic_step", stepping)
    monkeypatch.setattr(policy.actor, "sample", sampling)
    agent, _ = critic_bench.fit_td(cfg, "attention", "sac+policy_target", data, data, critic_bench.QUICK, policy=policy)
    assert "next_action" not in fields[0], "the recorded next action is not in the batch"
    assert len(drawn) == critic_bench.QUICK.updates and agent.actor is policy.actor and agent.alpha == policy.alpha
    with pytest.raises(config.ConfigError, match="policy_target needs a dataset flown by a trained policy"):
        critic_bench.fit_td(cfg, "baseline", "sac+policy_target", data, data, critic_bench.QUICK)


def test_a_demonstrations_design_fits_the_scripted_episodes_a_run_seeds_and_its_conservative_gap(monkeypatch):
    """demonstrations: the critic step of a run that seeds its replay (train.demonstrations) and, with
    sac.demonstration_conservative, draws the gap's batch from their states: the same episodes as the run's."""
    base = config.scenario_config(config.load(["config.yaml"]), "competent")
    cfg = config.deep_merge(base, {"train": {"demonstrations": 2}, "sac": {"demonstration_conservative": 1.0}})
    policy = critic_bench._agent(cfg, "baseline", "sac", critic_bench.QUICK, (3, 31, 2), 1)
    data = critic_bench.collect(cfg, critic_bench.trained_policy(cfg, policy), "train", 2)
    shown, states = critic_bench.demonstrated(cfg, policy.params, "policy_target+demonstrations")
    env = uav_env_factory(cfg)()
    steps = list(demonstration_steps(cfg, Schedule.from_config(cfg), 0, env))
    assert np.array_equal(shown.obs, np.stack([s.obs for s in steps])) and shown.count == 2
    assert np.array_equal(states.actions, np.stack([s.label for s in steps])), "the gap's labels: the clean actions"
    seen = []
    real = critic_step_module.critic_step

    def stepping(agent, buffer, rng, apart=None, draw=None):
        seen.append((buffer.size, draw))
        return real(agent, buffer, rng, apart, draw)

    monkeypatch.setattr(critic_bench, "critic_step", stepping)
    design = "policy_target+demonstrations"
    critic_bench.fit_td(cfg, "baseline", design, data, data, critic_bench.QUICK, policy=policy)
    assert seen[0][0] == len(data.obs) + len(steps) and seen[0][1] is not None
    for overlay, message in (
        ({"train": {"demonstrations": 0}}, "needs train.demonstrations > 0"),
        ({}, "expected policy_target beside demonstrations"),
    ):
        with pytest.raises(config.ConfigError, match=message):
            critic_bench.check_design(config.deep_merge(cfg, overlay), "demonstrations" if not overlay else design)


def test_bad_arguments_are_refused_before_any_work_naming_the_flag(tmp_path, capsys):
    for argv, message in (
        (["--designs", "sac,nope"], "--designs: got 'nope'"),
        (["--datasets", "policy"], "needs --policy-model"),
        (["--variants", "mlp"], "--variants: got 'mlp'"),
        (["--trained-critic", "nomodel"], "expected NAME:MODEL"),
        (["--data-sizes", "1,12"], "--data-sizes: got 1"),
        (["--exact-rollouts", "1"], "--exact-rollouts: got 1, expected 0 (none) or at least 2"),
        (["--window-offset", "-1"], "--window-offset: got -1, expected 0 or more steps"),
        (["--argmax-grid", "1"], "--argmax-grid: got 1, expected 0 (none) or at least 2"),
        (["--window-branches", "2"], "--window-branches: got 2, expected 0, or copies > 0 beside --argmax-grid"),
        (["--designs", "sac+policy_target"], "expected --datasets policy alone, got mix"),
    ):
        assert cli.main(["critic-bench", "--quick", "--out", str(tmp_path / "out"), *argv]) == 2
        assert message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_call_whose_designs_would_overfill_the_curve_figure_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    held = [f"design{k}" for k in range(len(metrics.palette()) - 1)] + ["sac"]  # the figure full
    rows = pd.DataFrame(
        [
            {
                "critic": "baseline",
                "design": d,
                "dataset": "mix",
                "split": "heldout",
                "updates": 1,
                "auc": 0.5,
                "spread_ratio": 0.0,
            }
            for d in held
        ]
    )
    (out / "auc_vs_updates.source.csv").write_text(source_data.text(rows[metrics.UPDATES_COLUMNS]))
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    argv = ["critic-bench", "--quick", "--variants", "baseline", "--no-references", "--out", str(out)]
    assert cli.main([*argv, "--designs", "sac,terminal25"]) == 2
    assert f"--designs: {len(held) + 1} designs in" in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    # a design the figure already holds takes no new colour: not refused (the check alone; nothing is fitted)
    import argparse

    from replication.commands import critic_bench as command

    args = argparse.Namespace(designs=["sac"], variants=["baseline"], out=str(out), data_sizes=[])
    command._check_curve_room(args)


def test_a_trained_critic_is_measured_on_the_episodes_its_own_policy_flies(tmp_path):
    from replication.learn.model import save_model
    from replication.learn.sac import SAC, SACParams

    model = tmp_path / "model.pt"
    torch.manual_seed(0)  # an untrained policy whose held-out flights both crash and arrive (unseeded, some do not)
    save_model(model, SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(16, 16))), "0" * 16)
    argv = ["critic-bench", "--quick", "--variants", "baseline", "--datasets", "policy", "--policy-model", str(model)]
    argv += ["--trained-critic", f"trained_sac:{model}", "--no-references", "--out", str(tmp_path / "out")]
    assert cli.main(argv) == 0
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    trained = summary[summary["design"] == "trained_sac"]
    assert list(trained["split"]) == ["heldout"] and list(trained["dataset"]) == ["policy"]
    assert trained["auc"].notna().all()


def test_a_model_of_another_team_size_is_refused_before_any_flight_naming_both_shapes(tmp_path, capsys):
    from replication.learn.model import save_model
    from replication.learn.sac import SAC, SACParams

    model = tmp_path / "model.pt"  # trained for 8 UAVs (observations of 51), given to the bench's 3-UAV config
    save_model(model, SAC("baseline", 8, 51, 2, SACParams(hidden_sizes=(16, 16))), "0" * 16)
    out = tmp_path / "out"
    for flags in (["--datasets", "policy", "--policy-model", str(model)], ["--trained-critic", f"sac8:{model}"]):
        argv = ["critic-bench", "--quick", "--variants", "baseline", "--no-references", "--out", str(out), *flags]
        assert cli.main(argv) == 2
        err = capsys.readouterr().err
        assert "trained for 8 UAVs with observations of size 51" in err and "env.n_uavs=3" in err, err
        assert "--scenario" in err
    assert not out.exists()


def test_with_counterfactual_actions_the_bench_fits_the_steps_not_flown_beside_the_flown_ones(monkeypatch):
    """train.counterfactual_actions on the bench as in training's replay: per flown step one transition with one
    UAV's action redrawn, from the flown state, as a replayed env steps it, a' the behaviour's; fitted, never scored."""
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    behaviour = critic_bench.controller_mix(cfg)
    data = critic_bench.collect(cfg, behaviour, "train", 2)
    assert critic_bench.counterfactuals(cfg, behaviour, data, "train") is None, "off by default"
    cfg = config.deep_merge(cfg, {"train": {"counterfactual_actions": 1}})
    branched = critic_bench.counterfactuals(cfg, behaviour, data, "train")
    assert len(branched.obs) == len(data.obs) and np.array_equal(branched.obs, data.obs)
    assert ((branched.action != data.action).any(axis=2).sum(axis=1) == 1).all(), "one UAV's action redrawn"
    assert np.isneginf(branched.returns).all() and (branched.ending == metrics.OTHER).all()
    env, last = uav_env_factory(cfg)(), np.flatnonzero(data.episode == 1)[-1]
    env.reset(seed=critic_bench.layouts("train", 2)[1])
    for row in np.flatnonzero(data.episode == 1)[:-1]:
        env.step(data.action[row])
    next_obs, _, terminated, _, info = env.step(branched.action[last])  # per-agent rewards in the competent env
    assert np.array_equal(next_obs.astype(np.float32), branched.next_obs[last])
    assert np.array_equal(np.float32(info["agent_rewards"]), branched.reward[last])
    assert bool(terminated) == bool(branched.terminated[last])
    sizes = []
    real = critic_step_module.critic_step

    def counting(agent, buffer, rng, *rest):
        sizes.append(buffer.size)
        return real(agent, buffer, rng, *rest)

    monkeypatch.setattr(critic_bench, "critic_step", counting)
    critic_bench.fit_td(cfg, "baseline", "sac", data, data, critic_bench.QUICK, counterfactual=branched)
    assert sizes[0] == 2 * len(data.obs)


def test_window_branches_fly_every_argmax_candidate_of_each_crash_window_on_and_are_read_where_they_were_fitted():
    """--window-branches: each candidate of each training crash-window pair flown on by the behaviour to the end,
    copies times, a' its next action; the same fits read on the training episodes (NAME_train), whose exact values
    are the behaviour's on the training layouts."""
    import argparse

    from replication.commands import critic_bench as command

    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    behaviour = critic_bench.controller_mix(cfg)
    data = critic_bench.collect(cfg, behaviour, "train", 8)
    rows, uavs, _ = critic_bench.detour_pairs(cfg, data)
    branches = critic_bench.window_branches(cfg, behaviour, data, "train", 2, 3)
    expected = collections.Counter()  # (state, first action) of every branch: each pair's candidates, twice
    for row, uav in zip(rows, uavs, strict=True):
        for candidate in critic_bench.candidate_actions(data.action[row], uav, 3):
            expected[data.obs[row].tobytes(), candidate.tobytes()] += 2
    stored = collections.Counter((o.tobytes(), a.tobytes()) for o, a in zip(branches.obs, branches.action, strict=True))
    assert len(rows) and all(stored[key] == count for key, count in expected.items())
    flies_on = (branches.next_obs[:-1] == branches.obs[1:]).all(axis=(1, 2))  # a branch's next step
    np.testing.assert_array_equal(branches.next_action[:-1][flies_on], branches.action[1:][flies_on])
    assert np.isneginf(branches.returns).all()
    args = argparse.Namespace(datasets=["mix"], policy_name="policy", data_sizes=[], window_branches=1, argmax_grid=3)
    datasets, _, branched, splits, _ = command._datasets(args, cfg, critic_bench.QUICK)
    assert splits == {"mix": "heldout", "mix_train": "train"}
    train, read = datasets["mix_train"]
    assert read.count == critic_bench.QUICK.train_episodes and np.array_equal(read.obs, datasets["mix"][0].obs)
    assert branched["mix_train"] is branched["mix"] and len(branched["mix"].obs) > 0
    critic_bench.measure_exact(cfg, behaviour, "mix_train", data.first(3), 2, split="train")
    with pytest.raises(RuntimeError, match="left the flown path"):  # training episodes replayed on held-out layouts
        critic_bench.measure_exact(cfg, behaviour, "mix_train", data.first(3), 2, split="heldout")


def test_the_exact_reference_replays_each_episode_and_scores_the_last_step_as_its_realised_return():
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    behaviour = critic_bench.controller_mix(cfg)
    data = critic_bench.collect(cfg, behaviour, "heldout", 6)
    q = critic_bench.exact_q(cfg, behaviour, data, "heldout", 2)
    decided = (data.ending != metrics.OTHER).any(axis=1)[:, None] & (data.steps_to_end < metrics.LAST_STEPS)[:, None]
    assert decided.any() and np.isfinite(q[np.broadcast_to(decided, q.shape)]).all()
    assert np.isnan(q[~np.broadcast_to(decided, q.shape)]).all()
    last = np.broadcast_to((data.steps_to_end == 0)[:, None] & decided, q.shape)
    assert np.allclose(q[last], data.returns[last], rtol=1e-6, atol=1e-6)  # (o, a) decides the last return
    moved = dataclasses.replace(data, action=data.action[::-1].copy())  # actions that were not flown there
    with pytest.raises(RuntimeError, match="left the flown path"):
        critic_bench.exact_q(cfg, behaviour, moved, "heldout", 1)


def test_the_detour_measure_counts_where_q_prefers_the_scripted_action_and_a_critic_is_read_per_crashing_uav():
    assert metrics.detour(np.array([1.0, 2.0, 3.0]), np.array([2.0, 2.0, 0.0])) == {
        "pairs": 3,
        "detour_preferred": 0.5,
        "detour_gain": pytest.approx(-2 / 3),
    }
    assert math.isnan(metrics.detour(np.array([]), np.array([]))["detour_preferred"])
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    data = critic_bench.collect(cfg, critic_bench.controller_mix(cfg), "heldout", 16)
    rows, uavs, instead = critic_bench.detour_pairs(cfg, data)
    assert len(rows) and (data.ending[rows, uavs] == metrics.CRASH).all()
    others = np.ones(instead.shape[:2], dtype=bool)
    others[np.arange(len(rows)), uavs] = False
    assert np.array_equal(instead[others], data.action[rows][others])  # only the crashing UAV's action changes
    agent = critic_bench._agent(cfg, "baseline", "sac", critic_bench.QUICK, data.obs.shape[1:] + (2,), 0)
    read = critic_bench.critic_detour(agent, cfg, data)
    assert read["pairs"] == len(rows) and -1 <= read["slope_cos"] <= 1


def test_a_crash_window_offset_k_steps_reads_the_steps_k_to_k_plus_2_before_the_crash_of_crashing_uavs_only():
    steps_to_end = np.array([7, 6, 5, 4, 3, 2, 1, 0])
    ending = np.array([[metrics.CRASH, metrics.OTHER]] * len(steps_to_end), dtype=object)
    data = types.SimpleNamespace(steps_to_end=steps_to_end, ending=ending)
    for offset, steps in ((0, [2, 1, 0]), (3, [5, 4, 3]), (6, [7, 6])):
        window = metrics.crash_window(data, offset)
        assert steps_to_end[window[:, 0]].tolist() == steps and not window[:, 1].any()


def test_the_bench_reads_an_earlier_window_into_its_own_files_and_compares_with_that_window_s_exact_slope(
    tmp_path, capsys
):
    argv = ["critic-bench", "--quick", "--variants", "baseline", "--designs", "sac", "--no-references"]
    out = str(tmp_path / "bench")
    assert cli.main([*argv, "--exact-rollouts", "2", "--window-offset", "3", "--out", out]) == 0
    names = {p.name for p in (tmp_path / "bench").iterdir()}
    windowed = {f"{stem}_offset3.{ext}" for stem in ("detour", "slope", "slope_exact") for ext in ("csv", "md")}
    assert windowed | {"exact_slope_offset3.csv", "summary.csv"} <= names
    assert not {"detour.csv", "slope.csv", "slope_exact.csv", "exact_slope.csv"} & names, "the last steps' untouched"
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    heldout = critic_bench.collect(
        cfg, critic_bench.controller_mix(cfg), "heldout", critic_bench.QUICK.heldout_episodes
    )
    rows = critic_bench.detour_pairs(cfg, heldout, 3)[0]
    early = len(rows)
    assert early and not set(rows) & set(critic_bench.detour_pairs(cfg, heldout)[0]), "other steps of each episode"
    detour = source_data.read(tmp_path / "bench" / "detour_offset3.csv", metrics.DETOUR_COLUMNS)
    assert (detour["pairs"] == early).all()
    gradient = pd.read_csv(tmp_path / "bench" / "exact_slope_offset3.csv")
    assert len(gradient) == early
    capsys.readouterr()
    assert cli.main([*argv, "--window-offset", "3", "--out", out]) == 0  # a later call: the stored early gradient
    assert "compared with the exact one" in capsys.readouterr().out
    agreement = source_data.read(tmp_path / "bench" / "slope_exact_offset3.csv", metrics.AGREEMENT_COLUMNS)
    assert sorted(agreement[["critic", "design"]].values.tolist()) == [["baseline", "sac"], ["behaviour", "exact_q"]]


def test_the_slope_measure_is_the_cosine_of_q_s_gradient_in_the_own_action_with_the_step_to_the_scripted_one():
    gradient = np.array([[1.0, 0.0], [0.0, 2.0], [1.0, 1.0], [0.0, 0.0]])
    step = np.array([[3.0, 0.0], [0.0, -1.0], [1.0, -1.0], [1.0, 0.0]])
    assert metrics.slope(gradient, step) == {"slope_toward": 0.25, "slope_cos": pytest.approx((1 - 1 + 0 + 0) / 4)}
    assert math.isnan(metrics.slope(np.zeros((0, 2)), np.zeros((0, 2)))["slope_cos"])
    # The critic's gradient is taken in the crashing UAV's own action: a Q linear in it gives that UAV's row.
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    data = critic_bench.collect(cfg, critic_bench.controller_mix(cfg), "heldout", 16)
    rows, uavs, _ = critic_bench.detour_pairs(cfg, data)

    class Linear:
        read = staticmethod(lambda q: q.min(dim=0).values)

        @staticmethod
        def q(obs, action):  # Q_i = (i + 1) (a_i0 - a_i1), both twins alike
            per_agent = (action * torch.tensor([1.0, -1.0])).sum(-1) * torch.arange(1.0, 1.0 + action.shape[1])
            return torch.stack((per_agent, per_agent))

    obs, action = torch.from_numpy(data.obs[rows]), torch.from_numpy(data.action[rows])
    gradient = critic_bench._own_slope(lambda o, a: Linear.read(Linear.q(o, a)), obs, action, uavs)
    assert np.allclose(gradient, (uavs + 1.0)[:, None] * np.array([1.0, -1.0]))


def test_the_argmax_read_takes_each_pair_s_best_candidate_keeps_the_flown_one_on_ties_and_scores_it_exactly():
    grid = counterfactual.action_grid(3)
    assert grid.shape == (9, 2) and {tuple(a) for a in grid} == {(x, y) for x in (-1, 0, 1) for y in (-1, 0, 1)}
    flown = np.array([[0.5, 0.25], [0.1, 0.2], [0.3, 0.4]], dtype=np.float32)
    joint = critic_bench.candidate_actions(flown, 1, 3)
    assert joint.shape == (10, 3, 2) and np.array_equal(joint[0], flown)
    assert np.array_equal(joint[1:, 1], grid) and (joint[:, [0, 2]] == flown[[0, 2]]).all(), "the others as flown"
    values = np.array([[0.0, 1.0, 0.5], [2.0, 2.0, 1.0], [0.0, -1.0, 3.0]])  # candidate 0 the flown action
    turns = np.array([[0.0, -1.0, 1.0], [0.0, -1.0, 1.0], [0.5, -1.0, 1.0]])
    scripted = np.array([-0.5, 1.0, -1.0])  # pair 0 turns as the scripted action, pair 1 stays, pair 2 turns away
    exact = np.array([[0.0, 2.0, -1.0], [1.0, 5.0, 5.0], [0.0, 0.0, -4.0]])
    assert metrics.argmax_read(values, turns, scripted, exact) == {
        "pairs": 3,
        "candidates": 3,
        "argmax_moves": pytest.approx(2 / 3),
        "argmax_turn_agrees": pytest.approx(1 / 3),
        "argmax_gain": pytest.approx((1 + 0 + 3) / 3),
        "argmax_exact_gain": pytest.approx((2 + 0 - 4) / 3),
        "argmax_exact_better": pytest.approx(1 / 3),
        "rank_corr": pytest.approx((0.5 - 0.5 - 1.5 / math.sqrt(3)) / 3),  # Spearman's rho per pair, ties averaged
        "drawn_exact_gain": pytest.approx(5 / 6),  # candidates 1 and 2 against the flown one, every pair
        "fixed_exact_gain": pytest.approx(2.0),  # candidate 1 on average: (2 + 4 + 0) / 3
    }
    unscored = metrics.argmax_read(values, turns, scripted)
    assert all(math.isnan(unscored[name]) for name in metrics.ARGMAX_EXACT)
    # The exact Q's own search: chosen on one half of the rollouts, scored on the other, both ways.
    even, odd = np.array([[0.0, 2.0, 1.0]]), np.array([[0.0, 1.0, 3.0]])
    read = metrics.exact_argmax_read(even, odd, np.zeros((1, 3)), np.zeros(1))
    assert read["argmax_gain"] == 2.0, "on all rollouts: candidate 2, (1 + 3) / 2"
    assert read["argmax_exact_gain"] == 1.0 and read["argmax_exact_better"] == 1.0, "1 on odd, 1 on even"
    assert read["rank_corr"] == pytest.approx(0.5), "the halves' Spearman: how far the noise lets a critic agree"


def test_the_exact_detour_is_in_the_critic_s_units_the_reward_scaled_as_in_the_td_target():
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    behaviour = critic_bench.controller_mix(cfg)
    data = critic_bench.collect(cfg, behaviour, "heldout", 16)
    doubled = {**cfg, "sac": {**cfg["sac"], "reward_scale": 2 * cfg["sac"]["reward_scale"]}}
    gain = critic_bench.exact_detour(cfg, behaviour, data, "heldout", 1)["detour_gain"]
    assert gain != 0
    assert critic_bench.exact_detour(doubled, behaviour, data, "heldout", 1)["detour_gain"] == 2 * gain


def test_the_exact_slope_is_a_central_difference_in_the_critic_s_units_on_common_noise_with_two_halves():
    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    behaviour = critic_bench.controller_mix(cfg)
    data = critic_bench.collect(cfg, behaviour, "heldout", 16)
    rows, _, _ = critic_bench.detour_pairs(cfg, data)
    even, odd = critic_bench.exact_slope(cfg, behaviour, data, "heldout", 2)
    assert even.shape == odd.shape == (len(rows), 2) and np.isfinite(even).all() and (even != odd).any()
    doubled = {**cfg, "sac": {**cfg["sac"], "reward_scale": 2 * cfg["sac"]["reward_scale"]}}
    assert np.array_equal(critic_bench.exact_slope(doubled, behaviour, data, "heldout", 2)[0], 2 * even)
    assert metrics.slope_agreement(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([[2.0, 0.0], [0.0, -3.0]])) == {
        "exact_toward": 0.5,
        "exact_cos": 0.0,
    }


def test_a_policy_s_dataset_is_the_same_whatever_the_global_torch_stream_and_leaves_it_as_it_was():
    import torch

    cfg = config.scenario_config(config.load(["config.yaml"]), "competent")
    agent = critic_bench._agent(cfg, "baseline", "sac", critic_bench.QUICK, (3, 31, 2), 0)
    behaviour = critic_bench.trained_policy(cfg, agent)
    datasets = []
    for seed in (1, 2):
        torch.manual_seed(seed)
        datasets.append(critic_bench.collect(cfg, behaviour, "heldout", 3))
        assert torch.initial_seed() == seed, "the global stream is left as it was"
    assert np.array_equal(datasets[0].obs, datasets[1].obs) and np.array_equal(datasets[0].action, datasets[1].action)


def test_a_design_name_merges_its_parts_overlays_and_a_size_design_sets_the_network_s_layers():
    assert critic_bench.design_overlay("mirror+terminal25+narrow") == {
        "critic_mirror": True,
        "critic_terminal_share": 0.25,
        "hidden_sizes": [64, 64],
    }
    from replication.learn.sac import SACParams

    params = SACParams.from_config({**config.load(["config.yaml"])["sac"], **critic_bench.design_overlay("wide")})
    assert params.hidden_sizes == (512, 512)
    with pytest.raises(config.ConfigError, match="got 'tiny' in 'mirror\\+tiny', expected one of"):
        critic_bench.design_overlay("mirror+tiny")
