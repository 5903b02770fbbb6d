"""One imitation-reference run: demonstrations of ``scripted``, the actor fitted to them, its held-out evaluation.

Writes the run files our runs write where they apply: ``final_eval.csv`` (labelled ``imitation``) and
``provenance.json``. The reference table summarises its final evaluation beside the hand-written controllers.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from pathlib import Path

import torch

from replication.config import config_hash
from replication.contracts import FINAL_EVAL_FILE
from replication.episodes import evaluation
from replication.learn import imitation
from replication.outputs import write_text
from replication.provenance import machine_provenance, write_provenance

NAME = "imitation"  # its policy name in final_eval.csv and reference.csv


def run(cfg: Mapping, seed: int, samples: int, gradient_steps: int, out_dir: str | Path) -> dict:
    """Collect ``samples`` env steps, fit for ``gradient_steps``, evaluate on the held-out set, write the files."""
    torch.set_num_threads(1)
    started = time.perf_counter()
    data = imitation.collect(cfg, seed, samples)
    actor, loss = imitation.fit(cfg, data, seed, gradient_steps)
    wall = time.perf_counter() - started

    @torch.no_grad()
    def policy(obs):
        return actor.deterministic(torch.from_numpy(obs)).numpy()

    out_dir = Path(out_dir)
    write_text(out_dir / FINAL_EVAL_FILE, evaluation.final_eval(policy, cfg, NAME, seed).to_csv(index=False))
    provenance = {
        "variant": NAME,
        "seed": seed,
        "config_hash": config_hash(cfg),
        "wall_seconds": round(wall, 3),
        "episodes": data.episodes,
        "env_steps": len(data.obs),
        "update_rounds": gradient_steps,
        "final_loss": loss,
        **machine_provenance(),
    }
    write_provenance(out_dir, provenance)
    return provenance
