"""Two renderings of one figure side by side with their pixel difference: how a review shows a changed PNG."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from PIL import Image

from replication.outputs import atomic_path


def side_by_side(old_png: bytes, new_png: bytes, out: Path | str) -> None:
    """Write old | new | difference (changed pixels in red over the faded new image) as one PNG."""
    old, new = (np.asarray(Image.open(io.BytesIO(b)).convert("RGB")) for b in (old_png, new_png))
    height, width = max(old.shape[0], new.shape[0]), max(old.shape[1], new.shape[1])
    canvas = [np.full((height, width, 3), 255, np.uint8) for _ in range(2)]
    canvas[0][: old.shape[0], : old.shape[1]] = old
    canvas[1][: new.shape[0], : new.shape[1]] = new
    changed = np.any(canvas[0] != canvas[1], axis=2)
    difference = (255 - (255 - canvas[1]) // 4).astype(np.uint8)
    difference[changed] = (220, 30, 30)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(out) as tmp:
        Image.fromarray(np.concatenate([*canvas, difference], axis=1)).save(tmp, format="PNG")
