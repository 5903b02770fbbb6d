"""``model.pt``: the trained actor and critic of a run, with what is needed to rebuild them."""

from __future__ import annotations

import io
from pathlib import Path

import torch

from replication.errors import ModelError
from replication.learn.sac import SAC, SACParams
from replication.outputs import atomic_path


def save_model(path: str | Path, agent: SAC, config_hash: str) -> None:
    """Atomically write the actor and critic weights with their architecture: the same weights, the same bytes."""
    payload = {
        "variant": agent.variant,
        "shape": dict(agent.shape),
        "hidden_sizes": list(agent.params.hidden_sizes),
        "attention_heads": agent.params.attention_heads,
        **({"critic_layer_norm": True} if agent.params.critic_layer_norm else {}),  # only where it departs
        **({"critic_input": agent.params.critic_input} if agent.params.critic_input != "joint" else {}),
        **({"critic_ensemble": agent.params.critic_ensemble} if agent.params.critic_ensemble else {}),
        **({"critic_dropout": agent.params.critic_dropout} if agent.params.critic_dropout else {}),
        **(
            {"critic_hidden_sizes": list(agent.params.critic_hidden_sizes)}
            if agent.params.critic_hidden_sizes is not None
            else {}
        ),
        **(
            {
                "value_bins": agent.params.critic_value_bins,
                "value_range": [agent.params.critic_value_min, agent.params.critic_value_max],
            }
            if agent.params.critic_value_bins
            else {}
        ),
        "config_hash": config_hash,
        "actor": agent.actor.state_dict(),
        "critic": agent.critic.state_dict(),
    }
    if agent.events:  # with event critics Q is read through all of them
        payload["reward_scale"] = agent.params.reward_scale
        kinds = {e.name: getattr(agent.params, f"{e.name}_critic") for e in agent.events}
        payload["events"] = {e.name: {"kind": kinds[e.name], "reward": e.reward} for e in agent.events}
        payload |= {f"{e.name}_critic": e.critic.state_dict() for e in agent.events}
    buffer = io.BytesIO()  # saved to a file, torch names the archive's folder after it: a temporary, random name
    torch.save(payload, buffer)
    with atomic_path(path) as tmp:
        tmp.write_bytes(buffer.getvalue())


def require_team(path: str | Path, agent: SAC, n_uavs: int, n_obstacles: int, obs_dim: int, fix: str) -> None:
    """ModelError unless the model at ``path`` was trained for ``n_uavs`` UAVs with observations of size ``obs_dim``
    (the env's): the message names both shapes, the config's keys and ``fix``, what to give instead."""
    shape = agent.shape
    if (shape["n_agents"], shape["obs_dim"]) != (n_uavs, obs_dim):
        raise ModelError(
            f"model file {path} was trained for {shape['n_agents']} UAVs with observations of size "
            f"{shape['obs_dim']}, but the env built from the config has {n_uavs} UAVs with observations of size "
            f"{obs_dim} (env.n_uavs={n_uavs}, env.n_obstacles={n_obstacles}); {fix}"
        )


def load_model(
    path: str | Path, variant: str | None = None, n_agents: int | None = None, obs_dim: int | None = None
) -> SAC:
    """Rebuild a SAC agent (actor and critic) from ``model.pt``; check it against what the caller expects."""
    path = Path(path)
    if not path.is_file():
        raise ModelError(f"model file {path} does not exist: train the run first")
    try:
        payload = torch.load(path, weights_only=True)
    except Exception as exc:  # torch raises several types for corrupt files
        raise ModelError(f"model file {path} is unreadable ({type(exc).__name__}: {exc})") from exc
    shape = payload["shape"]
    checks = {
        "variant": (variant, payload["variant"]),
        "n_agents": (n_agents, shape["n_agents"]),
        "obs_dim": (obs_dim, shape["obs_dim"]),
    }
    for key, (want, got) in checks.items():
        if want is not None and want != got:
            raise ModelError(f"model file {path}: {key} is {got!r}, expected {want!r}")
    events = payload.get("events", {})
    params = SACParams(
        hidden_sizes=tuple(payload["hidden_sizes"]),
        attention_heads=payload["attention_heads"],
        critic_layer_norm=payload.get("critic_layer_norm", False),
        critic_input=payload.get("critic_input", "joint"),
        critic_ensemble=payload.get("critic_ensemble", 0),
        critic_dropout=payload.get("critic_dropout", 0.0),
        critic_hidden_sizes=tuple(payload["critic_hidden_sizes"]) if "critic_hidden_sizes" in payload else None,
        reward_scale=payload.get("reward_scale", SACParams.reward_scale),
        critic_value_bins=payload.get("value_bins", 0),
        **dict(zip(("critic_value_min", "critic_value_max"), payload["value_range"], strict=True))
        if "value_range" in payload
        else {},
        **{f"{name}_critic": event["kind"] for name, event in events.items()},
    )
    rewards = {"event_rewards": {name: event["reward"] for name, event in events.items()}} if events else {}
    agent = SAC(payload["variant"], shape["n_agents"], shape["obs_dim"], shape["act_dim"], params, **rewards)
    agent.actor.load_state_dict(payload["actor"])
    agent.critic.load_state_dict(payload["critic"])
    for event in agent.events:
        event.critic.load_state_dict(payload[f"{event.name}_critic"])
    agent.critic.eval()  # a saved critic is read, not trained: without dropout where it has some
    return agent
