"""Every random stream of a run derives from (seed, purpose, ...) so that streams never share state.

One known overlap, kept so that committed bytes stay as they are: numpy's SeedSequence ignores trailing zero words,
so ``derive_seed(s, p)`` equals ``derive_seed(s, p, 0)``. Two call sites use a purpose both ways, and there two
streams meant to be apart are one: the demonstrations' noise (``"demonstrations"``) and demonstration episode 0's
layout, and the random reference's actions (``"reference"``) and held-out reference episode 0's layout. Each pair
draws a layout and noise or actions from the same bits; no learner sees the layout stream as noise, so no result
rests on it. A new stream should give its purpose its own name or a non-zero word (tests/test_seeding.py pins it).
"""

from __future__ import annotations

import zlib

import numpy as np


def derive_seed(seed: int, purpose: str, *extra: int) -> int:
    """A 32-bit seed for ``purpose`` (e.g. "env", "torch", "exploration") of run ``seed``."""
    words = [int(seed), zlib.crc32(purpose.encode()), *map(int, extra)]
    return int(np.random.SeedSequence(words).generate_state(1)[0])
