"""Departures from the paper: each knob's default is the paper's behaviour and its alternative does what it says;
the DAG and validate-env accept exactly the listed departures; every output of a departing configuration says so;
the test never departs (held-out episodes run under the paper's rules)."""

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
import torch
import yaml
from conftest import ROOT, copy_repo, snakemake

from replication import cli, config, departures
from replication.checks import validate_env as validate
from replication.errors import ConfigError
from replication.learn import train
from replication.learn.critic_step import sample_batch
from replication.learn.replay import NStepWindow, realised_returns
from replication.learn.sac import INITIAL_ALPHA, SAC, SACParams
from replication.spec import judged, load_spec
from replication.world.env import MultiUAVEnv
from replication.world.params import EnvParams, RewardParams

SPEC = load_spec(ROOT / "paper" / "spec.yaml")
SMOKE = ("--configfile", "tests/smoke.yaml")


# ---------------------------------------------------------------- n-step returns
def test_n_step_window_sums_discounted_rewards_and_masks_only_a_termination():
    window = NStepWindow(3, 0.5)
    obs = [np.full((2, 1), float(t)) for t in range(6)]
    out = []
    for t, r in enumerate([1.0, 2.0, 4.0, 8.0]):
        out += window.push(obs[t], t, r, obs[t + 1], terminated=t == 3, episode_over=t == 3)
    # (action, return, next obs, terminated, discount): full windows bootstrap after 3 steps; the last two are cut
    # by the termination at step 3, which masks the bootstrap of every transition that reaches it.
    got = [(a, float(ret), float(nxt[0, 0]), term, disc) for _, a, ret, nxt, term, disc in out]
    assert got == [
        (0, 1 + 0.5 * 2 + 0.25 * 4, 3.0, False, 0.125),
        (1, 2 + 0.5 * 4 + 0.25 * 8, 4.0, True, 0.125),
        (2, 4 + 0.5 * 8, 4.0, True, 0.25),
        (3, 8.0, 4.0, True, 0.5),
    ]
    assert not window.pending


def test_n_step_window_bootstraps_a_truncated_episode_and_keeps_per_agent_rewards():
    window = NStepWindow(2, 0.9)
    first = window.push("o0", "a0", np.array([1.0, 3.0]), "o1", terminated=False, episode_over=False)
    assert first == []
    out = window.push("o1", "a1", np.array([2.0, 0.0]), "o2", terminated=False, episode_over=True)  # timeout
    (o0, _, r0, n0, t0, d0), (o1, _, r1, n1, t1, d1) = out
    np.testing.assert_allclose(r0, [1 + 0.9 * 2, 3.0])
    assert (o0, n0, t0, d0) == ("o0", "o2", False, pytest.approx(0.81))
    assert (o1, n1, t1, d1) == ("o1", "o2", False, pytest.approx(0.9)) and list(r1) == [2.0, 0.0]


def test_td_target_bootstraps_with_each_transition_s_own_discount():
    torch.manual_seed(0)
    agent = SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(16, 16), n_step=3))
    next_obs, reward, terminated = torch.rand(4, 3, 31), torch.rand(4), torch.tensor([0.0, 0.0, 1.0, 0.0])
    discount = torch.tensor([0.98**3, 0.98**2, 0.98**3, 0.98])
    torch.manual_seed(1)
    y = agent.td_target(reward, next_obs, terminated, discount)
    torch.manual_seed(1)  # the same next actions: the soft value is recovered from the one-step target
    one_step = agent.td_target(reward, next_obs, terminated)
    soft_value = (one_step - 0.25 * reward[:, None]) / 0.98
    expected = 0.25 * reward[:, None] + discount[:, None] * (1 - terminated)[:, None] * soft_value
    torch.testing.assert_close(y, expected)
    torch.testing.assert_close(y[2], 0.25 * reward[2].expand(3))  # a termination never bootstraps


def _smoke(overlay: dict) -> dict:
    return config.validate(config.deep_merge(config.load(["config.yaml", "tests/smoke.yaml"]), overlay))


def test_n_step_training_stores_n_step_transitions_and_runs(tmp_path):
    trainer = train.Trainer(_smoke({"sac": {"n_step": 3, "episodes": 2}}), "baseline", 0)
    trainer.train(progress=False)
    size = trainer.buffer.size
    assert size == trainer.env_steps  # every step becomes one transition once its episode ends
    discounts = set(trainer.buffer.discount[:size].tolist())
    allowed = {float(np.float32(0.98**k)) for k in (1, 2, 3)}
    assert discounts <= allowed and float(np.float32(0.98**3)) in discounts


# ---------------------------------------------------------------- crash-tolerant episodes
def into_obstacle(**params) -> MultiUAVEnv:
    """UAV 0 flying at full speed into an obstacle 30 px ahead; the others parked far from everything."""
    env = MultiUAVEnv(params=EnvParams(**params))
    layout = {
        "target": [100.0, 560.0],
        "obstacles": [[400.0, 300.0]] + [[700.0, 80.0 + 110 * k] for k in range(4)],
        "uavs": [[350.0, 300.0, 30.0, 0.0], [150.0, 100.0, 5.0, 0.0], [150.0, 300.0, 5.0, math.pi]],
    }
    env.reset(seed=0, options={"layout": layout})
    return env


def gaps(env: MultiUAVEnv) -> np.ndarray:
    """Edge-to-edge gaps (px) of each UAV to every obstacle and every other UAV, from the env's layout."""
    p, layout = env.params, env.layout
    uavs = layout["uavs"][:, :2]
    to_obstacles = np.hypot(*(uavs[:, None] - layout["obstacles"][None]).transpose(2, 0, 1))
    to_uavs = np.hypot(*(uavs[:, None] - uavs[None]).transpose(2, 0, 1))
    np.fill_diagonal(to_uavs, np.inf)
    return np.hstack([to_obstacles - p.obstacle_radius - p.uav_radius, to_uavs - 2 * p.uav_radius])


def test_push_back_returns_the_uav_outside_the_obstacle_and_penalises_it_once():
    env = into_obstacle(on_collision="push_back")
    before = env.layout["uavs"][:, :2]
    _, reward, terminated, truncated, info = env.step(np.zeros((3, 2), np.float32))
    assert not terminated and not truncated and info["outcome"] == "running"
    np.testing.assert_array_equal(info["uav_state"][0, :2], before[0])  # back where it was
    gap = np.hypot(*(info["uav_state"][0, :2] - env.layout["obstacles"][0])) - 20.0 - 10.0
    assert gap >= 0
    assert list(info["collided"]) == [True, False, False]
    np.testing.assert_array_equal(info["reward_terms"]["collision"], [-150.0, 0.0, 0.0])
    paper = into_obstacle()  # the paper's rule: the same step ends the episode as a collision
    _, _, terminated, _, info = paper.step(np.zeros((3, 2), np.float32))
    assert terminated and info["outcome"] == "collision_obstacle"
    np.testing.assert_array_equal(info["reward_terms"]["collision"], [-150.0, 0.0, 0.0])


def test_push_back_episodes_end_only_on_success_or_timeout():
    env = MultiUAVEnv(params=EnvParams(on_collision="push_back", max_steps=120))
    rng = np.random.default_rng(0)
    collisions = 0
    for seed in range(4):
        env.reset(seed=seed)
        while True:
            _, _, terminated, truncated, info = env.step(rng.uniform(-1, 1, (3, 2)).astype(np.float32))
            collisions += int(info["collided"].sum())
            assert np.all(gaps(env) >= 0), "no UAV is ever left inside an obstacle or another UAV"
            if terminated or truncated:
                break
        assert info["outcome"] in ("success", "timeout")
    assert collisions > 0


# ---------------------------------------------------------------- proximity shaping
def _potential(info, coef, d0) -> np.ndarray:
    """Phi_i from an info dict, computed here from the positions (not with the env's own code)."""
    pos, obstacles = info["uav_state"][:, :2], info["obstacles"]
    gaps = [np.hypot(*(pos[:, None] - obstacles[None, :, :2]).transpose(2, 0, 1)) - obstacles[None, :, 2] - 10.0]
    uav = np.hypot(*(pos[:, None] - pos[None]).transpose(2, 0, 1)) - 20.0
    np.fill_diagonal(uav, np.inf)
    gaps = np.concatenate([gaps[0], uav], axis=1)
    return -coef * np.maximum(0.0, 1.0 - gaps / d0).sum(axis=1)


def test_proximity_shaping_telescopes_to_the_potential_difference_at_gamma_1():
    """Sum of F over an episode = Phi(s_T) - Phi(s_0), with Phi(s_T) = 0 at a termination (Ng et al. 1999)."""
    coef, d0 = 5.0, 80.0
    env = MultiUAVEnv(
        params=EnvParams(reward=RewardParams(proximity_coef=coef, proximity_distance=d0, shaping_gamma=1.0))
    )
    rng = np.random.default_rng(3)
    for seed in range(5):
        _, info = env.reset(seed=seed)
        start, total = _potential(info, coef, d0), np.zeros(3)
        while True:
            _, _, terminated, truncated, info = env.step(rng.uniform(-1, 1, (3, 2)).astype(np.float32))
            total += info["reward_terms"]["proximity"]
            if terminated or truncated:
                break
        end = np.zeros(3) if terminated else _potential(info, coef, d0)  # a terminal state's potential is 0
        np.testing.assert_allclose(total, end - start, atol=1e-9)


def test_proximity_shaping_is_off_by_default_and_per_uav_when_on():
    plain = MultiUAVEnv()
    plain.reset(seed=0)
    assert "proximity" not in plain.step(np.zeros((3, 2), np.float32))[4]["reward_terms"]
    shaped = into_obstacle(reward=RewardParams(proximity_coef=5.0, proximity_distance=60.0))
    layout = shaped.layout
    layout["uavs"][0, 0] = 320.0  # 50 px of gap; after a 25 px step, 25 px: closer, not yet a collision
    shaped.reset(options={"layout": layout})
    info = shaped.step(np.full((3, 2), [-1.0, 0.0], np.float32))[4]
    assert info["reward_terms"]["proximity"][0] < 0  # UAV 0 closes on its obstacle
    np.testing.assert_allclose(info["agent_rewards"].sum() * 15, sum(v.sum() for v in info["reward_terms"].values()))


def test_shaping_gamma_must_be_the_learner_s_discount():
    with pytest.raises(config.ConfigError, match="env.reward.shaping_gamma: got 0.9, expected sac.gamma"):
        _smoke({"env": {"reward": {"proximity_coef": 5, "shaping_gamma": 0.9}}})


# ---------------------------------------------------------------- the test never departs
def test_judging_puts_the_paper_s_episode_rules_back():
    cfg = _smoke({"env": {"on_collision": "push_back", "reward": {"proximity_coef": 5}}})
    rules = judged(cfg["env"])
    assert rules["on_collision"] == "terminate" and rules["reward"]["proximity_coef"] == 0.0
    assert {k: v for k, v in rules.items() if k not in ("on_collision", "reward")} == {
        k: v for k, v in cfg["env"].items() if k not in ("on_collision", "reward")
    }
    trainer = train.Trainer(cfg, "baseline", 0)
    assert trainer.env.params.on_collision == "push_back"
    assert trainer.eval_env.params.on_collision == "terminate" and trainer.eval_env.params.reward.proximity_coef == 0
    assert judged(config.load(["config.yaml"])["env"]) == config.load(["config.yaml"])["env"]


def test_every_spec_entry_has_a_scope_and_only_env_values_are_the_test_s_world():
    assert all(entry["scope"] in ("world", "training") for entry in SPEC.values())
    assert all(key.startswith("env.") for key, entry in SPEC.items() if entry["scope"] == "world")


def _departing(tree: dict, key: str, value) -> dict:
    """``tree`` with the dotted ``key`` set to ``value`` (added where absent)."""
    head, _, rest = key.partition(".")
    return {**tree, head: _departing(tree.get(head, {}), rest, value) if rest else value}


def _departed_value(paper):
    """A value other than the paper's, of the same kind."""
    if isinstance(paper, str):
        return {"terminate": "push_back"}[paper]
    if isinstance(paper, bool):
        return not paper
    return paper * 4 + 1


@pytest.mark.parametrize("key", sorted(k for k, e in SPEC.items() if k.startswith("env.") and e["scope"] == "training"))
def test_a_departure_of_a_training_scoped_env_value_leaves_the_judged_env_the_paper_s(key):
    paper_env = config.load(["config.yaml"])["env"]
    departed = _departing(paper_env, key[len("env.") :], _departed_value(SPEC[key]["value"]))
    assert departed != paper_env
    assert EnvParams.from_config(judged(departed, SPEC)) == EnvParams.from_config(paper_env)


@pytest.mark.parametrize("key", sorted(k for k, e in SPEC.items() if e["scope"] == "world"))
def test_a_departure_of_a_world_scoped_value_is_the_test_s_own_condition(key):
    paper_env = config.load(["config.yaml"])["env"]
    departed = _departing(paper_env, key[len("env.") :], _departed_value(SPEC[key]["value"]))
    assert judged(departed, SPEC) == departed


def test_the_dearer_crash_scenarios_are_judged_under_the_paper_s_collision_penalty():
    for name in ("own_penalty", "own_push_back_penalty"):
        env = config.load(["config.yaml", "paper/scenarios/competent.yaml", f"paper/scenarios/{name}.yaml"])["env"]
        assert env["reward"]["collision_penalty"] == 600
        judged_env = judged(env, SPEC)
        assert judged_env["reward"]["collision_penalty"] == 150
        assert judged_env.get("on_collision", "terminate") == "terminate"


# ---------------------------------------------------------------- learned alpha, critic norm, actor gradient
def test_auto_alpha_moves_toward_the_target_entropy():
    torch.manual_seed(0)
    agent = SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(16, 16), alpha="auto"))
    obs = torch.rand(64, 3, 31)
    assert agent.alpha == pytest.approx(INITIAL_ALPHA)
    _, log_prob = agent.update_actor(obs)
    assert -log_prob > agent.target_entropy  # the fresh policy is more random than the target (-2 nats) ...
    for _ in range(20):
        agent.update_actor(obs)
    assert agent.alpha < INITIAL_ALPHA  # ... so alpha falls
    agent.target_entropy = 50.0  # a target above the policy's entropy: alpha rises
    before = agent.alpha
    for _ in range(20):
        agent.update_actor(obs)
    assert agent.alpha > before
    fixed = SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(16, 16)))
    assert fixed.alpha == 0.2 and not hasattr(fixed, "log_alpha")


def test_auto_alpha_survives_a_checkpoint():
    params = SACParams(hidden_sizes=(16, 16), alpha="auto")
    agent, other = SAC("baseline", 3, 31, 2, params), SAC("baseline", 3, 31, 2, params)
    for _ in range(5):
        agent.update_actor(torch.rand(8, 3, 31))
    other.load_state_dict(agent.state_dict())
    assert other.alpha == agent.alpha != INITIAL_ALPHA


@pytest.mark.parametrize("variant", ["baseline", "attention"])
def test_critic_layer_norm_normalises_each_hidden_layer_and_is_off_by_default(variant):
    torch.manual_seed(0)
    plain = SAC(variant, 3, 31, 2, SACParams(hidden_sizes=(16, 16)))
    normed = SAC(variant, 3, 31, 2, SACParams(hidden_sizes=(16, 16), critic_layer_norm=True))
    extra = set(normed.critic.state_dict()) - set(plain.critic.state_dict())
    assert extra == {f"norms.{k}.{p}" for k in (0, 1) for p in ("weight", "bias")}
    assert not any("norm" in k for k in plain.critic.state_dict())
    q, _ = normed.critic(torch.rand(5, 3, 31), torch.rand(5, 3, 2))
    assert q.shape == (2, 5, 3) and torch.isfinite(q).all()


@pytest.mark.parametrize("variant", ["baseline", "attention"])
def test_own_actor_gradient_differentiates_q_i_through_a_i_only(variant):
    def gradient_of_q0_wrt_a1(mode):
        torch.manual_seed(0)
        agent = SAC(variant, 3, 31, 2, SACParams(hidden_sizes=(16, 16), actor_gradient=mode))
        action = torch.rand(4, 3, 2, requires_grad=True)
        q = agent.policy_q(torch.rand(4, 3, 31), action)
        (grad,) = torch.autograd.grad(q[:, :, 0].sum(), action)
        return grad

    own, every = gradient_of_q0_wrt_a1("own"), gradient_of_q0_wrt_a1("all")
    assert torch.count_nonzero(own[:, 1:]) == 0 and torch.count_nonzero(own[:, 0]) > 0
    assert torch.count_nonzero(every[:, 1]) > 0
    torch.manual_seed(0)
    agent = SAC(variant, 3, 31, 2, SACParams(hidden_sizes=(16, 16), actor_gradient="own"))
    obs, action = torch.rand(4, 3, 31), torch.rand(4, 3, 2)
    torch.testing.assert_close(agent.policy_q(obs, action), agent.critic(obs, action)[0])  # the same values


# ---------------------------------------------------------------- the departure check
def test_validate_env_accepts_listed_departures_and_refuses_a_key_the_config_keeps():
    cfg = _smoke({"sac": {"n_step": 3}})
    mismatches = validate.compare(validate.within(SPEC, cfg), cfg)
    assert [str(m) for m in mismatches if not m.resizable] == ["sac.n_step: paper §3.4 says 1, config has 3"]
    marked, problems = validate.with_departures(SPEC, mismatches, {"sac.n_step": "why"})
    assert problems == [] and [m.key for m in marked if m.departed] == ["sac.n_step"]
    _, problems = validate.with_departures(SPEC, mismatches, {"sac.n_step": "why", "sac.gamma": "why", "sac.wind": "x"})
    assert problems == [
        "departures.sac.gamma: the config keeps the paper's value 0.98; list only the paper values it changes",
        "departures.sac.wind: not a key of paper/spec.yaml; a departure names a paper value",
    ]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("scenario", "message"),
    [
        ("sac: {n_step: 3}", "sac.n_step: paper §3.4 says 1, config has 3"),
        ("env: {on_collision: push_back}", "env.on_collision: paper §3.2 says terminate, config has push_back"),
        (
            "sac: {n_step: 3}\ndepartures: {sac.n_step: 'r', sac.tau: 'r'}",
            "departures.sac.tau: the config keeps the paper's value 0.01",
        ),
        ("departures: {env.wind: 'r'}", "departures.env.wind: not a key of paper/spec.yaml"),
    ],
)
def test_an_unlisted_or_wrongly_listed_departure_stops_the_dag_naming_it(tmp_path, scenario, message):
    repo = copy_repo(tmp_path)
    (repo / "paper" / "scenarios" / "bad.yaml").write_text(scenario + "\n")
    (repo / "with_bad.yaml").write_text("scenarios: [bad]\n")
    result = snakemake(repo, "-n", *SMOKE, "with_bad.yaml", check=False)
    assert result.returncode != 0 and message in result.stdout + result.stderr


@pytest.mark.slow
def test_a_listed_departure_passes_validate_env_and_writes_departures_md(tmp_path):
    repo = copy_repo(tmp_path)
    scenario = {"sac": {"n_step": 3}, "departures": {"sac.n_step": "faster credit"}, "variants": ["baseline"]}
    (repo / "paper" / "scenarios" / "deep.yaml").write_text(yaml.safe_dump(scenario))
    (repo / "with_deep.yaml").write_text("scenarios: [deep]\nseeds: [0]\n")
    plan = snakemake(repo, "-n", "-p", "scenarios", *SMOKE, "with_deep.yaml").stdout
    assert "--departure sac.n_step --out" in plan
    assert "results/smoke/figures/deep/departures.md" in plan
    snakemake(repo, "-j2", "results/smoke/figures/deep/departures.md", *SMOKE, "with_deep.yaml")
    text = (repo / "results/smoke/figures/deep/departures.md").read_text()
    assert text.startswith("# Departures from the paper: 1\n")
    assert "| `sac.n_step` | 1 (§3.4) | 3 | faster credit |" in text and departures.JUDGED_UNDER_PAPER_RULES in text
    rows = pd.read_csv(repo / "results/smoke/figures/deep/departures.csv")
    assert rows.to_dict("records") == [
        {"key": "sac.n_step", "section": "§3.4", "paper": 1, "config": 3, "reason": "faster credit"}
    ]


@pytest.mark.slow
def test_validate_env_reports_a_listed_departure_and_refuses_an_unlisted_one(tmp_path, capsys):
    cfg = _smoke({"sac": {"n_step": 3}})
    path = tmp_path / "run.yaml"
    path.write_text(config.config_slice(cfg, config.RUN_SECTIONS))
    base = ["validate-env", "--config", str(path), "--allow-resized", "--spec", str(ROOT / "paper/spec.yaml")]
    assert cli.main([*base, "--out", str(tmp_path / "refused.json")]) == 2
    assert "sac.n_step: paper §3.4 says 1, config has 3" in capsys.readouterr().err
    assert not (tmp_path / "refused.json").exists()
    assert cli.main([*base, "--departure", "sac.n_step", "--out", str(tmp_path / "env_spec.json")]) == 0
    assert yaml.safe_load((tmp_path / "env_spec.json").read_text())["departures"] == [
        "sac.n_step: paper §3.4 says 1, config has 3"
    ]


@pytest.mark.slow
def test_claims_table_and_verdicts_of_a_departing_configuration_say_so(smoke_dag, tmp_path):
    results, figures = smoke_dag / "results/smoke", smoke_dag / "results/smoke/figures"
    runs = sorted(str(p.parent) for p in (smoke_dag / "results/smoke/runs").glob("*/*/seed*/final_eval.csv"))
    keys = {"sac.n_step": "faster credit", "env.on_collision": "more samples"}
    for command in ("table", "claims"):
        sliced = yaml.safe_load((results / "config" / f"{command}.yaml").read_text())
        path = tmp_path / f"{command}.yaml"
        path.write_text(yaml.safe_dump({**sliced, "departures": keys}))
        extra = ["--claims", str(ROOT / "paper/claims.yaml")] if command == "claims" else []
        argv = [command, "--config", str(path), "--episodes", str(results / "episodes.parquet")]
        argv += ["--eval", str(results / "eval.parquet"), "--reference", str(figures / "reference.csv"), *extra]
        argv += [
            "--runs",
            *runs,
            "--out-md",
            str(tmp_path / f"{command}.md"),
            "--out-csv",
            str(tmp_path / f"{command}.csv"),
        ]
        assert cli.main(argv) == 0
        title, blank, note = (tmp_path / f"{command}.md").read_text().splitlines()[:3]
        assert title.startswith("# ") and blank == ""
        assert note == departures.note(keys) and "Departs from the paper in 2 value(s)" in note
        plain = (figures / f"{'table1_results' if command == 'table' else command}.md").read_text()
        assert (tmp_path / f"{command}.md").read_text() == departures.with_note(plain, keys)
    regime = tmp_path / "regime"
    regime.mkdir()
    for name in ("claims.csv", "table1_results.csv", "reference.csv"):
        (regime / name).write_bytes((figures / name).read_bytes())
    (regime / "departures.csv").write_text("key,section,paper,config,reason\nsac.n_step,§3.4,1,3,why\n")
    argv = ["verdicts", "--regime", f"plain:{figures}", f"deep:{regime}"]
    assert cli.main([*argv, "--out-md", str(tmp_path / "v.md"), "--out-csv", str(tmp_path / "v.csv")]) == 0
    header = next(line for line in (tmp_path / "v.md").read_text().splitlines() if line.startswith("| claim"))
    assert "| plain |" in header and "| deep (departs: 1) |" in header


@pytest.mark.parametrize("study", ["departures.yaml", "scaling.yaml"])
def test_the_studies_build_on_the_competent_configuration(study):
    competent = config.read_overlay(ROOT / "paper/scenarios/competent.yaml")
    main = config.read_overlay(ROOT / "paper" / study)
    assert {k: main[k] for k in competent} == competent
    merged = config.load(["config.yaml", f"paper/{study}"])
    assert config.config_hash(merged) == config.config_hash(
        config.validate(config.deep_merge(config.load(["config.yaml"]), competent))
    ), "so the study's main runs are the competent regime's"


def test_the_learned_regime_is_competent_plus_its_listed_departures_and_shares_the_screening_s_runs():
    competent = config.validate(config.load(["config.yaml", "paper/scenarios/competent.yaml"]))
    learned = config.load(["config.yaml", "paper/scenarios/learned.yaml", "paper/learned.yaml"])
    changed = {
        f"{section}.{key}"
        for section in ("env", "sac", "exploration", "train")
        for key, value in learned[section].items()
        if competent[section].get(key) != value
    }
    assert changed == set(learned["departures"]) | {"sac.actor_gradient"}  # own: an assumption, not a departure
    screened = config.load(["config.yaml", "paper/departures.yaml", "paper/scenarios/learned.yaml"])
    assert "learned" in screened["scenarios"]
    assert config.config_hash(config.validate(learned)) == config.config_hash(config.validate(screened))


def test_a_screening_summary_marks_the_scenarios_that_depart():
    from replication.analysis import screening

    rows = [
        dict.fromkeys(screening.COLUMNS, 0.5) | {"scenario": name, "variant": "baseline", "n_seeds": 2, "episodes": 300}
        for name in ("competent", "dep_n_step")
    ]
    summary = pd.DataFrame(rows, columns=screening.COLUMNS).assign(passes_straight_episode=None)
    references = pd.DataFrame([{"policy": "straight", "episodes": 202, "success_rate": 0.53}])
    assert screening.with_departures(summary, {}) is summary  # nothing departs: today's columns and bytes
    marked = screening.with_departures(summary, {"dep_n_step": ["sac.n_step"]})
    assert list(marked["departures"]) == ["", "sac.n_step"]
    assert screening.to_csv(marked).splitlines()[0].endswith(",departures")
    text = screening.to_markdown(marked, references)
    assert "**Scenarios here depart from the paper**" in text and departures.JUDGED_UNDER_PAPER_RULES in text
    assert "| dep_n_step | baseline |" in text and text.count("`sac.n_step` |") == 1 and "| nothing |" in text


PAPER_BEHAVIOUR = {  # every departure knob and the actor-gradient assumption, set explicitly to today's default
    "env": {"on_collision": "terminate", "reward": {"proximity_coef": 0, "proximity_distance": 60.0}},
    "sac": {"n_step": 1, "critic_layer_norm": False, "actor_gradient": "all", "alpha": 0.2, "demonstration_bc": 0},
    "train": {"demonstrations": 0},
}


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["baseline", "attention"])
def test_the_knobs_at_their_defaults_train_today_s_bytes(smoke_runs, smoke_cfg, tmp_path, variant):
    cfg = config.validate(config.deep_merge(smoke_cfg, PAPER_BEHAVIOUR))
    assert config.config_hash(cfg) != config.config_hash(smoke_cfg)  # other keys, so another run folder ...
    train.run(cfg, variant, 0, tmp_path, progress=False)
    for name in ("episodes.csv", "eval.csv", "diagnostics.csv"):  # ... and the very same training
        assert (tmp_path / name).read_bytes() == (smoke_runs[variant, 0] / name).read_bytes(), name


# ---------------------------------------------------------------- demonstrations
def test_demonstrations_fill_the_replay_with_scripted_episodes_before_training():
    cfg = _smoke({"train": {"demonstrations": 3}, "sac": {"episodes": 1}})
    trainer = train.Trainer(cfg, "baseline", 0)
    trainer.seed_replay()
    steps = trainer.demonstration_steps
    assert steps > 0 and trainer.buffer.size == steps and trainer.env_steps == 0  # not the run's own steps
    # The transitions are scripted's actions with the training's noise: mostly close to the expert's clean action.
    expert = train.controllers.scripted(trainer.env.params)
    clean = np.stack([expert(o) for o in trainer.buffer.obs[:steps]])
    assert np.median(np.abs(trainer.buffer.action[:steps] - clean)) < 0.35
    again = train.Trainer(cfg, "baseline", 0)
    again.seed_replay()
    np.testing.assert_array_equal(again.buffer.action[:steps], trainer.buffer.action[:steps])  # seeded
    fresh = train.Trainer(cfg, "baseline", 0)
    fresh.train(progress=False)
    assert fresh.provenance()["demonstration_steps"] == steps and fresh.env_steps > 0
    assert "demonstration_steps" not in train.Trainer(_smoke({}), "baseline", 0).provenance()


# ---------------------------------------------------------------- behaviour cloning on the demonstrations
def test_the_bc_term_pulls_the_actor_to_the_demonstrated_actions_and_is_off_by_default():
    def distance_after_updates(bc):
        torch.manual_seed(0)
        agent = SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(16, 16), demonstration_bc=bc))
        demo = torch.rand(32, 3, 31), torch.full((32, 3, 2), 0.5)
        for _ in range(100):
            agent.update_actor(torch.rand(32, 3, 31), demo if bc else None)
        return (agent.actor.deterministic(demo[0]) - demo[1]).abs().mean().item()

    assert distance_after_updates(10.0) < 0.5 * distance_after_updates(0.0)
    assert SACParams().demonstration_bc == 0


@pytest.mark.parametrize("variant", ["baseline", "attention"])
def test_the_critic_free_control_takes_no_gradient_from_the_critic_and_is_off_by_default(variant):
    """With critic_free_actor the actor's step is the same whatever the critic says; without it, it is not."""

    def actor_after_step(critic_free: bool, critic_seed: int) -> torch.Tensor:
        torch.manual_seed(0)
        agent = SAC(variant, 3, 31, 2, SACParams(hidden_sizes=(16, 16), critic_free_actor=critic_free))
        torch.manual_seed(critic_seed)
        for p in agent.critic.parameters():
            p.data.normal_()
        torch.manual_seed(1)
        agent.update_actor(torch.rand(32, 3, 31))
        return torch.cat([p.detach().flatten() for p in agent.actor.parameters()])

    assert torch.equal(actor_after_step(True, 1), actor_after_step(True, 2)), "the critic does not reach the actor"
    assert not torch.equal(actor_after_step(False, 1), actor_after_step(False, 2))
    assert SACParams().critic_free_actor is False


def test_a_critic_free_run_trains_its_critic_at_smoke_size(tmp_path):
    cfg = _smoke({"sac": {"critic_free_actor": True}})
    train.run(cfg, "attention", 0, tmp_path, progress=False)
    episodes = pd.read_csv(tmp_path / "episodes.csv")
    assert episodes["critic_loss"].notna().any() and episodes["actor_loss"].notna().any()


def test_the_bc_term_labels_the_seeded_states_with_scripted_s_clean_actions_and_survives_a_checkpoint(tmp_path):
    cfg = _smoke({"train": {"demonstrations": 2}, "sac": {"episodes": 6, "demonstration_bc": 1.0}})
    trainer = train.Trainer(cfg, "baseline", 0)
    trainer.seed_replay()
    demos = trainer.demonstrations
    assert len(demos.obs) == trainer.demonstration_steps == trainer.buffer.size
    np.testing.assert_array_equal(demos.obs, trainer.buffer.obs[: len(demos.obs)])
    expert = train.controllers.scripted(trainer.env.params)
    np.testing.assert_array_equal(demos.actions, np.stack([expert(o) for o in demos.obs]))  # clean, not flown
    assert train.Trainer(_smoke({"train": {"demonstrations": 2}}), "baseline", 0).demonstrations is None
    # Resumed from the checkpoint of episode 4 (checkpoint_every), the run goes on as the run trained through.
    whole = train.Trainer(cfg, "baseline", 0)
    whole.train(checkpoint=tmp_path / "ckpt.pt", progress=False)
    resumed = train.Trainer(cfg, "baseline", 0)
    resumed.load_checkpoint(tmp_path / "ckpt.pt")
    assert resumed.episode == 4
    np.testing.assert_array_equal(resumed.demonstrations.actions, demos.actions)
    resumed.train(progress=False)
    pd.testing.assert_frame_equal(pd.DataFrame(resumed.episode_rows), pd.DataFrame(whole.episode_rows))


def test_the_bc_term_without_demonstrations_is_refused_naming_both_keys():
    cfg = config.deep_merge(config.load(["config.yaml", "tests/smoke.yaml"]), {"sac": {"demonstration_bc": 1.0}})
    with pytest.raises(config.ConfigError, match=r"sac.demonstration_bc: got 1.0.*train.demonstrations"):
        config.validate(cfg)
    learned = config.load(["config.yaml", "paper/scenarios/learned.yaml"])
    config.validate({"sac": learned["sac"]}, sections=["sac"])  # a job's slice without train is not refused


# ---------------------------------------------------------------- letting the critic take over from the demonstrations
def test_the_bc_weight_falls_linearly_to_zero_at_its_named_episode_and_is_constant_by_default():
    params = SACParams(hidden_sizes=(16,), demonstration_bc=10.0, demonstration_bc_until=100)
    annealed = SAC("baseline", 3, 31, 2, params)
    assert [annealed.bc_weight(e) for e in (0, 50, 100, 150)] == [10.0, 5.0, 0.0, 0.0]
    constant = SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(16,), demonstration_bc=10.0))
    assert constant.bc_weight(299) == 10.0 and SACParams().demonstration_bc_until == 0
    held = SAC(
        "baseline", 3, 31, 2, SACParams(demonstration_bc=10.0, demonstration_bc_from=150, demonstration_bc_until=200)
    )
    assert [held.bc_weight(e) for e in (0, 150, 175, 200, 299)] == [10.0, 10.0, 5.0, 0.0, 0.0]
    assert SACParams().demonstration_bc_from == 0  # the fall starts at once: the schedule above


class _PrefersHalfSpeed(torch.nn.Module):
    """A stand-in twin critic whose Q_i is highest where agent i's action is (0.5, 0.5)."""

    def forward(self, obs, action, need_weights=False):
        q = -(action - 0.5).square().sum(-1)  # (B, N)
        return torch.stack([q, q + 1.0]), None


def test_the_q_filter_clones_only_the_demonstrated_actions_the_critic_prefers_to_the_policy_s():
    torch.manual_seed(0)
    params = SACParams(hidden_sizes=(16,), demonstration_bc=1.0, demonstration_bc_q_filter=True)
    agent = SAC("baseline", 3, 31, 2, params)
    agent.critic = _PrefersHalfSpeed()
    demo_obs = torch.rand(8, 3, 31)
    policy = agent.actor.deterministic(demo_obs).detach()
    demo_action = policy.clone()
    demo_action[:4] = 0.5  # rated above the policy's action: cloned
    demo_action[4:] = policy[4:] + 0.9 * torch.sign(0.5 - policy[4:]) * -1  # further from 0.5: left alone
    loss = agent.cloning_loss(demo_obs, demo_action)
    kept = torch.zeros(8, 3, 1)
    kept[:4] = 1.0
    expected = ((agent.actor.deterministic(demo_obs) - demo_action).square() * kept).mean()
    assert agent.cloned_share == pytest.approx(0.5)
    assert loss.item() == pytest.approx(expected.item())
    # the unfiltered term is the plain MSE, as before the knob existed
    plain = SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(16,), demonstration_bc=1.0))
    plain.actor.load_state_dict(agent.actor.state_dict())
    assert plain.cloning_loss(demo_obs, demo_action).item() == pytest.approx(
        torch.nn.functional.mse_loss(plain.actor.deterministic(demo_obs), demo_action).item()
    )


def test_the_candidate_search_pulls_each_agent_s_mean_to_its_best_draw_where_it_beats_the_mean():
    params = SACParams(hidden_sizes=(16,), actor_candidates=6, actor_candidate_weight=2.0)
    agent = SAC("baseline", 3, 31, 2, params)
    agent.critic = _PrefersHalfSpeed()  # Q_i depends on agent i's own action alone: its best draw is nearest 0.5
    obs = torch.rand(8, 3, 31)
    action, _ = agent.actor.sample(obs)
    torch.manual_seed(5)
    pull = agent.candidate_pull(obs, action)
    torch.manual_seed(5)
    draws = torch.rand(8, 3, 6, 2) * 2 - 1  # the same draws: (row, agent, draw, action)
    mean = agent.actor.deterministic(obs).detach()
    distance = (draws - 0.5).square().sum(-1)
    best = draws.gather(2, distance.argmin(2)[..., None, None].expand(8, 3, 1, 2)).squeeze(2)
    keep = (distance.min(2).values < (mean - 0.5).square().sum(-1)).float()
    assert 0 < keep.mean() < 1
    assert agent.candidate_share == pytest.approx(keep.mean().item())
    assert pull.item() == pytest.approx(((mean - best).square() * keep[..., None]).mean().item(), rel=1e-6)
    # The loss carries it at its weight; the critic-free control carries neither Q nor the pull.
    torch.manual_seed(7)
    loss = agent.update_actor(obs)[0]
    assert 0 <= agent.candidate_share <= 1
    free = SAC("baseline", 3, 31, 2, dataclasses.replace(params, critic_free_actor=True))
    free.critic = _PrefersHalfSpeed()
    free.update_actor(obs)
    assert math.isnan(free.candidate_share) and math.isfinite(loss)
    with pytest.raises(ConfigError, match=r"sac.actor_candidates, sac.actor_candidate_weight: got -1, 1.0"):
        SAC("baseline", 3, 31, 2, SACParams(actor_candidates=-1))
    assert SACParams().actor_candidates == 0


def test_symmetric_sampling_keeps_the_demonstrations_apart_and_draws_its_share_of_every_batch_from_them():
    cfg = _smoke({"train": {"demonstrations": 2}, "sac": {"demonstration_share": 0.25}})
    trainer = train.Trainer(cfg, "baseline", 0)
    trainer.seed_replay()
    demos = trainer.demonstration_buffer
    assert trainer.buffer.size == 0 and demos.size == trainer.demonstration_steps > 0
    for _ in range(cfg["sac"]["batch_size"]):  # some online transitions
        obs = trainer.env.reset(seed=1)[0]
        trainer.buffer.add(obs, np.zeros((3, 2), np.float32), 0.0, obs, False)
    obs = sample_batch(trainer.agent.params, trainer.buffer, trainer.rng, demos)["obs"].numpy()
    size = cfg["sac"]["batch_size"]
    share = round(0.25 * size)
    assert len(obs) == size
    demo_rows = {row.tobytes() for row in demos.obs[: demos.size]}
    assert all(row.tobytes() not in demo_rows for row in obs[: size - share])
    assert all(row.tobytes() in demo_rows for row in obs[size - share :])
    assert train.Trainer(_smoke({"train": {"demonstrations": 2}}), "baseline", 0).demonstration_buffer is None


def test_the_demonstrations_own_pulse_probability_flies_them_alone_and_null_is_the_training_s():
    def seeded(demonstration_pulse_prob=None) -> train.Trainer:
        extra = {} if demonstration_pulse_prob is None else {"demonstration_pulse_prob": demonstration_pulse_prob}
        trainer = train.Trainer(
            _smoke({"train": {"demonstrations": 3, **extra}, "sac": {"demonstration_bc": 1.0}}), "baseline", 0
        )
        trainer.seed_replay()
        return trainer

    default, wide = seeded(), seeded(1.0)
    assert default.schedule.pulse_prob == wide.schedule.pulse_prob  # the online flights keep the training's
    same = seeded(default.schedule.pulse_prob)
    size = default.buffer.size
    assert same.buffer.size == size
    np.testing.assert_array_equal(same.buffer.action[:size], default.buffer.action[:size])
    np.testing.assert_array_equal(same.demonstrations.actions, default.demonstrations.actions)

    def off_label(trainer: train.Trainer) -> float:  # how far the flown action lies from the controller's own
        flown = trainer.buffer.action[: trainer.buffer.size]
        return float(np.abs(flown - trainer.demonstrations.actions).mean())

    assert off_label(wide) > off_label(default) + 0.2  # every step a uniform draw, not the label plus noise
    with pytest.raises(ConfigError, match="demonstration_pulse_prob"):
        _smoke({"train": {"demonstration_pulse_prob": 1.5}})


def test_a_counterfactual_is_the_step_one_uav_s_other_action_makes_from_the_flown_state():
    from replication.learn.counterfactual import counterfactual_steps

    env, twin = MultiUAVEnv(), MultiUAVEnv()
    obs, _ = env.reset(seed=11)
    rng = np.random.default_rng(0)
    flown = [rng.uniform(-0.2, 0.2, (3, 2)).astype(np.float32) for _ in range(3)]
    for action in flown:
        obs = env.step(action)[0]
    action = np.full((3, 2), 0.25, dtype=np.float32)
    steps = list(counterfactual_steps(twin, 11, flown, obs, action, np.random.default_rng(1), 3))
    assert len(steps) == 3
    for step in steps:
        assert (step.action != action).any(axis=1).sum() == 1  # one UAV's action redrawn, the others as flown
        replay = MultiUAVEnv()
        replay.reset(seed=11)
        for past in flown:
            replay.step(past)
        next_obs, reward, terminated, _, _ = replay.step(step.action)
        np.testing.assert_array_equal(step.next_obs, next_obs)
        assert step.reward == reward and step.terminated == terminated
    after = env.step(action)[0]  # the flown env is untouched by them
    with pytest.raises(RuntimeError, match="did not return to the state"):
        list(counterfactual_steps(twin, 11, flown, after, action, rng, 1))
    # With a horizon, a branch flies on by the policy from where its last step led, and stops where its episode ends.
    seen = []

    def policy(state):
        seen.append(state)
        return np.full((3, 2), -0.1, dtype=np.float32)

    start, _ = MultiUAVEnv().reset(seed=11)
    branch = list(counterfactual_steps(twin, 11, [], start, action, np.random.default_rng(2), 1, 4, policy))
    assert [step.depth for step in branch] == [0, 1, 2, 3] and not any(step.terminated for step in branch)
    assert np.array_equal(branch[0].obs, start) and (branch[0].action != action).any(axis=1).sum() == 1
    for previous, step, state in zip(branch[:-1], branch[1:], seen, strict=True):
        assert np.array_equal(step.obs, previous.next_obs) and np.array_equal(state, previous.next_obs)
        assert np.array_equal(step.action, np.full((3, 2), -0.1, dtype=np.float32))
    replay = MultiUAVEnv()  # the branch is the path its actions fly from the flown state
    replay.reset(seed=11)
    for step in branch:
        np.testing.assert_array_equal(replay.step(step.action)[0], step.next_obs)
    doomed = list(counterfactual_steps(twin, 11, flown, obs, action, np.random.default_rng(2), 1, 4, policy))
    assert len(doomed) == 1 and doomed[0].terminated  # every action there crashes: the branch ends with it
    with pytest.raises(ValueError, match="needs the policy"):
        list(counterfactual_steps(twin, 11, [], start, action, rng, 1, 2))


def _trained_then_resumed_alike(cfg, tmp_path) -> train.Trainer:
    """A baseline smoke run of ``cfg`` trained whole, once resumed from its checkpoint to the same episode rows."""
    whole = train.Trainer(cfg, "baseline", 0)
    whole.train(checkpoint=tmp_path / "ckpt.pt", progress=False)
    resumed = train.Trainer(cfg, "baseline", 0)
    resumed.load_checkpoint(tmp_path / "ckpt.pt")
    resumed.train(progress=False)
    pd.testing.assert_frame_equal(pd.DataFrame(resumed.episode_rows), pd.DataFrame(whole.episode_rows))
    return whole


@pytest.mark.slow
def test_counterfactual_branches_fill_the_replay_beside_the_flown_steps_and_resume_byte_for_byte(tmp_path):
    cfg = _smoke({"train": {"counterfactual_actions": 1, "counterfactual_horizon": 2}, "sac": {"episodes": 6}})
    whole = _trained_then_resumed_alike(cfg, tmp_path)
    # a branch of one or two steps stored beside each flown step, none flown
    assert 2 * whole.env_steps < whole.buffer.size <= 3 * whole.env_steps
    with pytest.raises(ConfigError, match=r"train.counterfactual_actions: got 1 beside sac.n_step 2"):
        train.Trainer(_smoke({"train": {"counterfactual_actions": 1}, "sac": {"n_step": 2}}), "baseline", 0)
    with pytest.raises(ConfigError, match=r"train.counterfactual_horizon: got 3 without train.counterfactual_actions"):
        train.Trainer(_smoke({"train": {"counterfactual_horizon": 3}}), "baseline", 0)


@pytest.mark.slow
def test_crash_window_branches_follow_each_obstacle_crash_into_the_replay_and_resume_byte_for_byte(tmp_path):
    from replication.learn.counterfactual import CRASH_WINDOW_GRID, candidate_count

    cfg = _smoke({"train": {"crash_window_branches": 1}, "sac": {"episodes": 6}})
    whole = _trained_then_resumed_alike(cfg, tmp_path)
    crashes = sum(row["outcome"] == "collision_obstacle" for row in whole.episode_rows)
    assert crashes, "the smoke run crashes into an obstacle"
    # every crash branches at least a step per candidate, beside the flown steps
    assert whole.buffer.size - whole.env_steps >= crashes * candidate_count(CRASH_WINDOW_GRID)
    with pytest.raises(ConfigError, match=r"train.crash_window_branches: got 1 beside sac.n_step 2"):
        train.Trainer(_smoke({"train": {"crash_window_branches": 1}, "sac": {"n_step": 2}}), "baseline", 0)


def test_the_conservative_gap_raises_the_demonstrated_action_s_q_above_the_policy_s_on_the_demonstrated_states():
    torch.manual_seed(0)
    obs, act = torch.rand(16, 3, 31), torch.rand(16, 3, 2) * 2 - 1
    reward, next_obs, terminated = torch.rand(16, 3), torch.rand(16, 3, 31), torch.zeros(16)
    demo_obs, demo_action = torch.rand(16, 3, 31), torch.full((16, 3, 2), 0.5)

    def gap_after(weight: float, steps: int = 30) -> float:
        torch.manual_seed(1)
        agent = SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(32,), demonstration_conservative=weight))
        for _ in range(steps):
            agent.update_critic(obs, act, reward, next_obs, terminated, demonstration=(demo_obs, demo_action))
        with torch.no_grad():
            policy = agent.actor.deterministic(demo_obs)
            return float((agent.critic(demo_obs, demo_action)[0] - agent.critic(demo_obs, policy)[0]).mean())

    assert gap_after(1.0) > gap_after(0.0) + 0.05
    # Its value is the loss's extra term: the same step without the weight gives the TD loss alone.
    torch.manual_seed(2)
    agent = SAC("baseline", 3, 31, 2, SACParams(hidden_sizes=(16,), demonstration_conservative=2.0))
    with torch.no_grad():
        torch.manual_seed(3)
        y = agent.td_target(reward, next_obs, terminated)
        q = agent.critic(obs, act)[0]
        td = 0.5 * sum(torch.nn.functional.mse_loss(q[k], y).item() for k in range(2))
        policy_action, _ = agent.actor.sample(demo_obs)
        gap = (agent.critic(demo_obs, policy_action)[0] - agent.critic(demo_obs, demo_action)[0]).mean().item()
    torch.manual_seed(3)
    loss, _, _ = agent.update_critic(obs, act, reward, next_obs, terminated, demonstration=(demo_obs, demo_action))
    assert loss == pytest.approx(td + 2.0 * gap, rel=1e-5)
    assert agent.demonstration_gap == pytest.approx(-gap, rel=1e-5)
    assert SACParams().demonstration_conservative == 0.0


@pytest.mark.parametrize(
    "sac",
    [
        {"demonstration_share": 0.5, "critic_layer_norm": True},
        {"demonstration_bc": 1.0, "demonstration_bc_until": 6, "demonstration_bc_q_filter": True},
        {"mc_return_bound": True, "n_step": 2, "reward_assignment": "per_agent"},
        {"demonstration_bc": 1.0, "demonstration_bc_from": 3, "demonstration_bc_until": 5},
        {"demonstration_conservative": 1.0, "actor_candidates": 4, "actor_candidate_weight": 0.5},
    ],
    ids=[
        "symmetric_sampling",
        "annealed_q_filtered_bc",
        "monte_carlo_bound",
        "held_then_annealed_bc",
        "conservative_candidates",
    ],
)
def test_the_critic_takeover_knobs_train_at_smoke_size_and_resume_from_a_checkpoint_byte_for_byte(tmp_path, sac):
    cfg = _smoke({"train": {"demonstrations": 2}, "sac": {"episodes": 6, **sac}})
    whole = train.Trainer(cfg, "baseline", 0)
    whole.train(checkpoint=tmp_path / "ckpt.pt", progress=False)
    resumed = train.Trainer(cfg, "baseline", 0)
    resumed.load_checkpoint(tmp_path / "ckpt.pt")
    assert resumed.episode == 4
    resumed.train(progress=False)
    pd.testing.assert_frame_equal(pd.DataFrame(resumed.episode_rows), pd.DataFrame(whole.episode_rows))
    pd.testing.assert_frame_equal(pd.DataFrame(resumed.diagnostic_rows), pd.DataFrame(whole.diagnostic_rows))
    column = {"demonstration_bc_q_filter": "cloned_share", "mc_return_bound": "bound_share"}
    column["actor_candidates"] = "candidate_share"
    for knob in set(column) & set(sac):
        shares = pd.DataFrame(whole.diagnostic_rows)[column[knob]].dropna()
        assert len(shares) and shares.between(0, 1).all()
    if "demonstration_conservative" in sac:  # no cloning term: the demonstrations are kept for the critic's gap
        gaps = pd.DataFrame(whole.diagnostic_rows)["demonstration_gap"]
        assert whole.demonstrations is not None and gaps.notna().any()


def test_realised_returns_sum_the_scaled_discounted_rewards_to_a_termination_and_bound_nothing_when_cut_off():
    rewards = np.array([[1.0, 2.0], [0.0, -4.0], [10.0, 1.0]])  # 3 steps, 2 agents
    returns = realised_returns(rewards, gamma=0.5, scale=0.25, terminated=True)
    np.testing.assert_allclose(returns[:, 0], [0.25 * (1 + 0.5 * 0 + 0.25 * 10), 0.25 * (0 + 0.5 * 10), 2.5])
    np.testing.assert_allclose(returns[:, 1], [0.25 * (2 - 0.5 * 4 + 0.25 * 1), 0.25 * (-4 + 0.5 * 1), 0.25])
    assert np.isneginf(realised_returns(rewards, 0.5, 0.25, terminated=False)).all()
    assert realised_returns(np.array([3.0, 1.0]), 0.5, 1.0, terminated=True).tolist() == [3.5, 1.0]  # team reward


def test_the_monte_carlo_bound_floors_the_critic_target_where_it_is_higher_and_nowhere_else():
    params = SACParams(hidden_sizes=(16,), mc_return_bound=True)
    agent = SAC("baseline", 3, 31, 2, params)
    obs, act = torch.rand(8, 3, 31), torch.rand(8, 3, 2) * 2 - 1
    reward, next_obs, terminated = torch.rand(8, 3), torch.rand(8, 3, 31), torch.zeros(8)
    torch.manual_seed(1)
    y = agent.td_target(reward, next_obs, terminated)
    bound = torch.full((8, 3), -math.inf)
    bound[:4] = y[:4] + 1.0  # above the TD target: it becomes the target
    bound[4:6] = y[4:6] - 1.0  # below: no effect
    q = agent.critic(obs, act)[0].detach()
    floored = torch.maximum(y, bound)
    expected = 0.5 * sum(torch.nn.functional.mse_loss(q[k], floored).item() for k in range(2))
    torch.manual_seed(1)
    loss, _, _ = agent.update_critic(obs, act, reward, next_obs, terminated, return_bound=bound)
    assert loss == pytest.approx(expected, rel=1e-6)
    assert agent.bound_share == pytest.approx(0.5)


@pytest.mark.parametrize("n_step", [1, 3])
def test_the_monte_carlo_bound_is_each_transition_s_realised_return_once_its_episode_ends(n_step):
    cfg = _smoke({"train": {"demonstrations": 2}, "sac": {"mc_return_bound": True, "n_step": n_step, "episodes": 2}})
    trainer = train.Trainer(cfg, "baseline", 0)
    trainer.seed_replay()
    buffer, p = trainer.buffer, trainer.agent.params
    assert buffer.size == trainer.demonstration_steps and "return_bound" in buffer.fields
    bound = buffer.return_bound[: buffer.size].astype(np.float64)
    if n_step == 1:  # within a terminated episode G_t = scale r_t + gamma G_{t+1}, and G_T = scale r_T
        end = np.flatnonzero(buffer.terminated[: buffer.size])[0]
        scaled = p.reward_scale * buffer.reward[: end + 1]
        np.testing.assert_allclose(bound[end], scaled[end], rtol=1e-6)
        np.testing.assert_allclose(bound[:end], scaled[:end] + p.gamma * bound[1 : end + 1], rtol=1e-5)
    assert not np.isnan(bound).any()
    trainer.train(progress=False)  # online episodes get theirs too, and none is left pending
    assert trainer.episode_slots == [] and trainer.episode_rewards == []
    online = buffer.return_bound[trainer.demonstration_steps : buffer.size]
    done = buffer.terminated[trainer.demonstration_steps : buffer.size].astype(bool)
    assert len(online) == trainer.env_steps and np.isfinite(online[done]).all()
    assert train.Trainer(_smoke({}), "baseline", 0).buffer.return_bound is None  # off by default: no field


@pytest.mark.parametrize(
    ("overlay", "message"),
    [
        ({"sac": {"demonstration_bc_until": 50}}, r"sac.demonstration_bc_until: got 50, expected .*bc > 0"),
        ({"sac": {"demonstration_bc_q_filter": True}}, r"sac.demonstration_bc_q_filter: got True, expected .*bc > 0"),
        ({"sac": {"demonstration_share": 0.5}}, r"sac.demonstration_share: got 0.5, expected 0 unless train.demo"),
        (
            {"sac": {"demonstration_conservative": 1.0}},
            r"sac.demonstration_conservative: got 1.0, expected 0 unless train.demonstrations > 0",
        ),
        (
            {"train": {"demonstrations": 2}, "sac": {"demonstration_bc": 1.0, "demonstration_bc_until": 9999}},
            r"sac.demonstration_bc_until: got 9999, expected an episode <= sac.episodes",
        ),
        ({"train": {"demonstrations": 2}, "sac": {"demonstration_share": 1.0}}, r"sac.demonstration_share: got 1.0"),
        (
            {"train": {"demonstrations": 2}, "sac": {"demonstration_bc": 1.0, "demonstration_bc_from": 8}},
            r"sac.demonstration_bc_from: got 8, expected an episode before sac.demonstration_bc_until \(0\)",
        ),
        (
            {
                "train": {"demonstrations": 2},
                "sac": {"demonstration_bc": 1.0, "demonstration_bc_from": 8, "demonstration_bc_until": 6},
            },
            r"sac.demonstration_bc_from: got 8, expected an episode before sac.demonstration_bc_until \(6\)",
        ),
    ],
)
def test_a_critic_takeover_knob_without_what_it_acts_on_is_refused_in_one_line(overlay, message):
    with pytest.raises(config.ConfigError, match=message):
        config.validate(config.deep_merge(config.load(["config.yaml", "tests/smoke.yaml"]), overlay))


def test_the_demonstrations_are_flown_with_the_noise_on_the_action_whatever_the_placement():
    """The scripted controller has no pre-tanh sample: its demonstrations are the same under either placement."""
    flown = []
    for placement in ("after_tanh", "before_tanh"):
        cfg = _smoke({"train": {"demonstrations": 1}, "exploration": {"noise_placement": placement}})
        trainer = train.Trainer(cfg, "baseline", 0)
        trainer.seed_replay()
        flown.append(trainer.buffer.action[: trainer.buffer.size].copy())
    np.testing.assert_array_equal(*flown)
