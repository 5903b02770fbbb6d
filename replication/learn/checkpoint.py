"""A training run's checkpoint file: written atomically, read back only into the run it belongs to.

The trainer says what its state is (``Trainer.checkpoint_state``); this module owns the file: its format number,
its identity fields, and the one-line errors for a corrupt file, another format or another run's checkpoint.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import torch

from replication.errors import CheckpointError
from replication.outputs import atomic_path

FORMAT = 2  # 2: diagnostics rows


def save(path: Path, state: Mapping) -> None:
    """``state`` (with its ``format``) to ``path``, atomically: a killed job leaves the previous checkpoint."""
    with atomic_path(path) as tmp:
        torch.save({"format": FORMAT, **state}, tmp)


def load(path: Path, identity: Mapping) -> dict:
    """The checkpoint at ``path``; CheckpointError unless it is readable, of this format, and ``identity``'s run."""
    try:
        state = torch.load(path, weights_only=True)
    except Exception as exc:  # corrupt or truncated file
        raise CheckpointError(
            f"checkpoint {path} is unreadable ({type(exc).__name__}); delete it to start the run afresh"
        ) from exc
    if not isinstance(state, dict) or state.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {path} is not a format-{FORMAT} training checkpoint")
    for key, value in identity.items():
        if state.get(key) != value:
            raise CheckpointError(
                f"checkpoint {path} belongs to another run: its {key} is {state.get(key)!r}, this run's is "
                f"{value!r}; delete it or pass another --checkpoint"
            )
    return state
