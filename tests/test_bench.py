"""The benchmark's contract and its FLOP bookkeeping, at small sizes (no speed targets here: those are bench's)."""

import json

import pytest
import torch
from torch.utils.flop_counter import FlopCounterMode

from replication.checks import bench
from replication.learn.sac import SAC, SACParams

SMALL = SACParams(batch_size=8, hidden_sizes=(16, 16), attention_heads=2)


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
    update = bench._update_fn(agent, bench.random_batch(SMALL.batch_size, 3, 7, 2))
    recorder = bench._MatmulRecorder()
    with FlopCounterMode(display=False) as flops, recorder:
        update()
    recorded = sum(bench._matmul_flops(name, shapes) * n for (name, shapes), n in recorder.calls.items())
    counted = flops.get_flop_counts()["Global"]
    matmul_counted = sum(v for op, v in counted.items() if op.__name__.split(".")[0] in bench.MATMULS)
    assert recorded == matmul_counted > 0
    if variant == "baseline":  # only matrix products: FlopCounterMode's total is theirs
        assert recorded == flops.get_total_flops()
