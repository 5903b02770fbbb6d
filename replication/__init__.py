"""Replication of multi-UAV path planning with SAC and a multi-head attention critic.

Importing the package first applies the numeric profile (before numpy or torch loads: ``numeric_profile``), then
registers the environment as ``replication/MultiUAV-v0``.
"""

# isort: off
from replication import numeric_profile  # noqa: F401  (first: it sets what numpy and torch read when they load)

import gymnasium as gym

# isort: on

ENV_ID = "replication/MultiUAV-v0"

if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point="replication.world.env:MultiUAVEnv")
