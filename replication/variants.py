"""The variants: one registry from a variant name to its critic class and a one-line description.

This is the one place a new critic is registered. The CLI's ``--variant`` choices, the config schema's
``variants`` enum (a test keeps them equal), bench, the table and the claims read it. A critic is named by
``"module:Class"`` and imported only when a learner is built (``learn.critics.make_critic``), so the
analysis layer reads the registry without importing torch.

The paper compares :data:`TREATMENT` (with attention) against :data:`CONTROL` (without): Table 1's
difference column and every comparative claim are ``TREATMENT - CONTROL``.
"""

from __future__ import annotations

import dataclasses
import importlib


@dataclasses.dataclass(frozen=True)
class Variant:
    name: str
    critic: str  # "module:Class" of the twin critic (see learn/critics.py for what it must take and return)
    description: str
    takes_heads: bool = False  # whether the critic's constructor takes ``heads`` (sac.attention_heads)
    # whether its own (o_i, a_i) enters apart from the others' by construction; if not, ``sac.critic_input:
    # factored`` builds it with ``factored=True``
    factored: bool = False

    def critic_class(self) -> type:
        module, _, name = self.critic.partition(":")
        return getattr(importlib.import_module(module), name)


VARIANTS: dict[str, Variant] = {
    v.name: v
    for v in (
        Variant(
            "attention",
            "replication.learn.critics:AttentionCritic",
            "MAAC-style twin critic with multi-head attention over the other UAVs (the paper's method)",
            takes_heads=True,
            factored=True,
        ),
        Variant(
            "baseline",
            "replication.learn.critics:BaselineCritic",
            "classical double Q-network: twin MLPs on the same inputs, no attention",
        ),
    )
}
NAMES = tuple(VARIANTS)
TREATMENT, CONTROL = "attention", "baseline"
COMPARED = (TREATMENT, CONTROL)
