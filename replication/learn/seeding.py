"""Every random stream of a run derives from (seed, purpose, ...) so that streams never share state."""

from __future__ import annotations

import zlib

import numpy as np


def derive_seed(seed: int, purpose: str, *extra: int) -> int:
    """A 32-bit seed for ``purpose`` (e.g. "env", "torch", "exploration") of run ``seed``."""
    words = [int(seed), zlib.crc32(purpose.encode()), *map(int, extra)]
    return int(np.random.SeedSequence(words).generate_state(1)[0])
