"""Replication of multi-UAV path planning with SAC and a multi-head attention critic.

Importing the package registers the environment as ``replication/MultiUAV-v0``.
"""

import gymnasium as gym

ENV_ID = "replication/MultiUAV-v0"

if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point="replication.world.env:MultiUAVEnv")
