"""The run-file contracts (DESIGN §6): what a training run writes and what the analysis reads.

One home for these facts: the env labels episode ends with :data:`OUTCOMES`, ``learn.train`` writes the
columns below, and ``analysis.aggregate`` checks run files against them. Plain data, no imports: every
layer may read it.
"""

RUNNING = "running"  # the env's outcome while an episode goes on
OUTCOMES = ("success", "collision_obstacle", "collision_uav", "collision_wall", "timeout")  # how an episode ends
COLLISIONS = ("collision_obstacle", "collision_uav", "collision_wall")  # collision_wall only with env.lethal_walls
TERMINAL = ("success", *COLLISIONS)  # outcomes that terminate; a timeout truncates
# The steps before an obstacle crash, its own included, that the critic bench reads a crash window over and that
# train.crash_window_branches branches from.
CRASH_WINDOW_STEPS = 3

# The files of one run directory ({results}/runs/{variant}/seed{seed}/).
EPISODES_FILE = "episodes.csv"
EVAL_FILE = "eval.csv"
PROVENANCE_FILE = "provenance.json"
MODEL_FILE = "model.pt"
DIAGNOSTICS_FILE = "diagnostics.csv"
FINAL_EVAL_FILE = "final_eval.csv"

# episodes.csv: one row per training episode.
EPISODE_COLUMNS = [
    "variant",
    "seed",
    "episode",
    "return",
    "steps",
    "outcome",
    "success",
    "env_steps_total",
    "coverage",
    "critic_loss",
    "actor_loss",
    "attention_entropy",
]
# eval.csv: one row per evaluation on the fixed held-out env seeds.
EVAL_COLUMNS = ["variant", "seed", "episode", "return", "steps", "success_rate", "coverage"]
# diagnostics.csv: one row per training episode, what the learner believes and how the agents move: the mean Q
# of the episode's critic batches (both twins), the mean log-probability of the actor's batch actions, the share
# of agent-steps touching a wall, and mean |action| per action component k (action_abs_k; the UAVs' 0 = speed
# change, 1 = turn rate).
DIAGNOSTIC_COLUMNS = ["variant", "seed", "episode", "q_mean", "log_prob_mean", "wall_share"]
# final_eval.csv: the trained policy, deterministic, on the held-out reference env seeds, one row per episode.
FINAL_EVAL_COLUMNS = ["variant", "seed", "env_seed", "outcome", "return", "steps", "wall_share"]
# reference.csv: one row per reference controller (random, straight, scripted) on the same held-out set.
REFERENCE_COLUMNS = [
    "policy",
    "episodes",
    "success_rate",
    "collision_rate",
    "timeout_rate",
    "mean_return",
    "mean_steps",
]
# provenance.json: the fields the analysis reads (the file holds more: versions, CPU, git state).
PROVENANCE_FIELDS = ("variant", "seed", "wall_seconds", "update_rounds", "env_steps", "episodes")
# ... and one a run of the UAV world writes and the compute claim reads where every run has it (checks.compute)
ROUND_GFLOP_FIELD = "update_round_gflop"

# The peer learners (replication.peers): stable-baselines3's SAC, centralised, with the paper's fixed entropy
# coefficient and with SB3's automatic tuning. Their runs write final_eval.csv and provenance.json as ours do.
PEER_LEARNERS = ("sb3_sac", "sb3_sac_auto")
