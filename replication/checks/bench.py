"""``python -m replication bench``: env step, action and SAC-update costs against their matmul floor.

The floor of an update is its FLOPs (``torch.utils.flop_counter.FlopCounterMode``) divided by the
matmul throughput of this core at the update's own shapes: every mm/bmm/addmm/baddbmm the update
dispatches is recorded, replayed alone in this process and timed, and the best FLOP/s among them is
the throughput. Efficiency = floor / measured update time. The report also gives the time the update's
products take replayed one by one, each shape at its own rate: the update can't beat that either, and
what it spends beyond it is the non-matmul work (attention kernel, optimiser, element-wise ops, autograd).
"""

from __future__ import annotations

import json
from collections import Counter

import torch
from torch.utils._python_dispatch import TorchDispatchMode
from torch.utils.flop_counter import FlopCounterMode

from replication.checks.timing import best_of, median_step_us
from replication.learn.flops import random_batch, update_round
from replication.learn.sac import SAC, SACParams
from replication.variants import VARIANTS
from replication.world.env import MultiUAVEnv
from replication.world.params import EnvParams

MATMULS = {"mm", "bmm", "addmm", "baddbmm"}


class _MatmulRecorder(TorchDispatchMode):
    """Records the op name and argument shapes of every matrix product dispatched."""

    def __init__(self):
        super().__init__()
        self.calls: Counter = Counter()

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        name = func.__name__.split(".")[0]
        if name in MATMULS:
            shapes = tuple(tuple(a.shape) if isinstance(a, torch.Tensor) else a for a in args)
            self.calls[(name, shapes)] += 1
        return func(*args, **(kwargs or {}))


def _matmul_flops(name: str, shapes: tuple) -> int:
    """2 * m * k * n (times the batch) for one recorded product."""
    a, b = (shapes[1], shapes[2]) if name in ("addmm", "baddbmm") else (shapes[0], shapes[1])
    batch = a[0] if len(a) == 3 else 1
    return 2 * batch * a[-2] * a[-1] * b[-1]


def _matmul_replay(calls: Counter, repeats: int) -> tuple[float, float]:
    """Each of the update's matrix-product shapes replayed alone on fresh tensors: the best FLOP/s among
    them (the floor's rate) and the seconds all the update's products take at their own shapes' rates."""
    best, seconds_all = 0.0, 0.0
    for (name, shapes), count in calls.items():
        args = [torch.randn(s) if isinstance(s, tuple) else s for s in shapes]
        op = getattr(torch, name)
        seconds = best_of(lambda op=op, args=args: op(*args), repeats)
        best = max(best, _matmul_flops(name, shapes) / seconds)
        seconds_all += count * seconds
    return best, seconds_all


def measure(repeats: int = 30, params: SACParams | None = None, env_params: EnvParams | None = None) -> dict:
    """All benchmark numbers at paper sizes, as a flat dict (see the module docstring)."""
    torch.set_num_threads(1)
    torch.manual_seed(0)
    params = params or SACParams()
    env = MultiUAVEnv(env_params or EnvParams())
    n, obs_dim = env.observation_space.shape
    act_dim = env.action_space.shape[1]

    result: dict = {"env_step_us": median_step_us(env)}
    update_ms, floor_ms, matmul_ms, gflop, throughput = {}, {}, {}, {}, {}
    for variant in VARIANTS:
        agent = SAC(variant, n, obs_dim, act_dim, params)
        batch = random_batch(params.batch_size, n, obs_dim, act_dim)
        update = update_round(agent, batch)
        if "act_us" not in result:  # the actor is the same for every variant: time it once
            obs = batch[0][0]
            result["act_us"] = best_of(lambda obs=obs, agent=agent: agent.act(obs), 200) * 1e6
        update_ms[variant] = best_of(update, repeats) * 1e3
        recorder = _MatmulRecorder()
        with FlopCounterMode(display=False) as flops, recorder:  # one pass counts FLOPs and records shapes
            update()
        gflop[variant] = flops.get_total_flops() / 1e9
        throughput[variant], matmul_seconds = _matmul_replay(recorder.calls, repeats)
        floor_ms[variant] = flops.get_total_flops() / throughput[variant] * 1e3
        matmul_ms[variant] = matmul_seconds * 1e3
    result["update_ms"] = update_ms
    result["floor_ms"] = floor_ms
    result["matmul_replay_ms"] = matmul_ms
    result["gflop_per_update"] = gflop
    result["matmul_gflops_per_s"] = {v: throughput[v] / 1e9 for v in throughput}
    result["efficiency"] = {v: floor_ms[v] / update_ms[v] for v in update_ms}
    return result


def report(result: dict) -> str:
    """Human-readable lines for the terminal."""
    lines = [
        f"env step           {result['env_step_us']:8.1f} us",
        f"act (3 agents)     {result['act_us']:8.1f} us",
    ]
    for v in result["update_ms"]:
        lines.append(
            f"{v:<10} update {result['update_ms'][v]:7.2f} ms   floor {result['floor_ms'][v]:6.2f} ms   "
            f"{result['gflop_per_update'][v]:.2f} GFLOP at {result['matmul_gflops_per_s'][v]:.0f} GFLOP/s   "
            f"efficiency {result['efficiency'][v]:.2f}   matmuls replayed {result['matmul_replay_ms'][v]:6.2f} ms"
        )
    return "\n".join(lines)


JSON_KEYS = ("env_step_us", "act_us", "update_ms", "floor_ms", "efficiency")


def as_json(result: dict) -> str:
    """The benchmark's contract: one JSON object with exactly JSON_KEYS."""
    return json.dumps({k: result[k] for k in JSON_KEYS}, sort_keys=True)
