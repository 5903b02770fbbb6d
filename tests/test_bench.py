"""The benchmark's contract and its FLOP bookkeeping, at small sizes (no speed targets here: those are bench's)."""

import json

import pytest
import torch
from torch.utils.flop_counter import FlopCounterMode

from replication.checks import bench
from replication.learn import flops
from replication.learn.sac import SAC, SACParams

SMALL = SACParams(batch_size=8, hidden_sizes=(16, 16), attention_heads=2)


@pytest.mark.slow  # seconds of timed updates
def test_json_has_exactly_the_contract_keys_and_consistent_numbers():
    measured = bench.measure(repeats=2, params=SMALL)
    # The floor runs every FLOP at the best shape's rate, the replay each product at its own shape's rate.
    assert measured["floor_ms"]["baseline"] <= measured["matmul_replay_ms"]["baseline"]
    assert "matmuls replayed" in bench.report(measured)
    result = json.loads(bench.as_json(measured))
    assert tuple(sorted(result)) == tuple(sorted(bench.JSON_KEYS))
    assert result["env_step_us"] > 0 and result["act_us"] > 0
    for variant in ("attention", "baseline"):
        update, floor = result["update_ms"][variant], result["floor_ms"][variant]
        assert update > 0 and floor > 0
        assert result["efficiency"][variant] == pytest.approx(floor / update)


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_recorder_sees_every_matmul_flop_counter_mode_counts(variant):
    """The floor's throughput comes from the recorded shapes, so they must cover the update's matmul FLOPs."""
    torch.manual_seed(0)
    agent = SAC(variant, 3, 7, 2, SMALL)
    update = flops.update_round(agent, flops.random_batch(SMALL.batch_size, 3, 7, 2))
    recorder = bench._MatmulRecorder()
    with FlopCounterMode(display=False) as counter, recorder:
        update()
    recorded = sum(bench._matmul_flops(name, shapes) * n for (name, shapes), n in recorder.calls.items())
    counted = counter.get_flop_counts()["Global"]
    matmul_counted = sum(v for op, v in counted.items() if op.__name__.split(".")[0] in bench.MATMULS)
    assert recorded == matmul_counted > 0
    if variant == "baseline":  # only matrix products: FlopCounterMode's total is theirs
        assert recorded == counter.get_total_flops()


FAKE_MEASURED = {
    "env_step_us": 1.0,
    "act_us": 2.0,
    "update_ms": {"baseline": 3.0},
    "floor_ms": {"baseline": 1.5},
    "matmul_replay_ms": {"baseline": 2.0},
    "gflop_per_update": {"baseline": 0.1},
    "matmul_gflops_per_s": {"baseline": 50.0},
    "efficiency": {"baseline": 0.5},
}


def _bench_output(monkeypatch, capsys, *args: str) -> tuple[str, int]:
    """What `bench ARGS` prints, with the measurement canned, and how often it ran the walls."""
    from replication import cli
    from replication.commands import bench as command

    runs = []
    monkeypatch.setattr(bench, "measure", lambda repeats: FAKE_MEASURED)
    monkeypatch.setattr(command, "walls", lambda: runs.append(1) or {"redraw": (12.5, "checked 3 figure(s): 0 differ")})
    assert cli.main(["bench", *args]) == 0
    return capsys.readouterr().out, len(runs)


def test_the_walls_are_timed_only_when_asked_and_printed_beside_the_benchmark(monkeypatch, capsys):
    out, runs = _bench_output(monkeypatch, capsys)
    assert runs == 0 and "wall" not in out, "the plain bench stays as fast as it was"
    out, runs = _bench_output(monkeypatch, capsys, "--json")
    assert runs == 0 and tuple(sorted(json.loads(out))) == tuple(sorted(bench.JSON_KEYS))
    out, runs = _bench_output(monkeypatch, capsys, "--walls")
    assert runs == 1 and " ".join(out.splitlines()[-1].split()) == "redraw wall 12.5 s (checked 3 figure(s): 0 differ)"
    assert out.startswith(bench.report(FAKE_MEASURED))
    out, runs = _bench_output(monkeypatch, capsys, "--json", "--walls")
    assert json.loads(out) == {**json.loads(bench.as_json(FAKE_MEASURED)), "walls_s": {"redraw": 12.5}}


@pytest.mark.slow  # two commands in their own processes
def test_the_redraw_wall_times_a_check_of_committed_figures_and_refuses_a_folder_it_cannot_check(tmp_path):
    import shutil

    from conftest import ROOT

    from replication.checks.redraw_wall import redraw_wall
    from replication.errors import ReplicationError

    for name in ("fig3_reward.png", "fig3_reward.svg", "fig3_reward.source.csv"):
        shutil.copy(ROOT / "figures" / "competent" / name, tmp_path / name)
    seconds, summary = redraw_wall(tmp_path)
    assert seconds > 0 and summary == "checked 1 figure(s): 0 differ"
    (tmp_path / "fig3_reward.source.csv").unlink()
    with pytest.raises(ReplicationError, match="without source data"):
        redraw_wall(tmp_path)
